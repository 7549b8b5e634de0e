#include "pipeline/show/frame_rate_governor.h"

#include <algorithm>
#include <cmath>

namespace ulr {

double FrameRateGovernor::ScaleFor(double now) const {
  if (options_.target_fps <= 0.0 || !moving(now)) return 1.0;
  return moving_scale_;
}

void FrameRateGovernor::Drawn(double now, double scale, double seconds) {
  dirty_ = false;
  refined_ = scale >= 1.0 && !moving(now);
  if (options_.target_fps <= 0.0 || !(seconds > 0.0)) return;
  // A frame's cost grows with its pixels, scale^2: the scale whose frame would take the
  // target's time, moved there halfway (in the log) so that one noisy frame cannot swing it.
  const double target = 1.0 / options_.target_fps;
  const double ideal = scale * std::sqrt(target / seconds);
  const double next = std::sqrt(std::max(moving_scale_, 1e-3) * std::max(ideal, 1e-3));
  moving_scale_ = std::clamp(next, options_.min_scale, 1.0);
}

}  // namespace ulr
