#include "pipeline/show/frame_rate_governor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ulr {
namespace {

// A renderer whose frame takes `full_seconds` x scale^2.
double FrameSeconds(double full_seconds, double scale) { return full_seconds * scale * scale; }

TEST(FrameRateGovernor, HoldsTheTargetWhileMovingAndRefinesAtRest) {
  FrameRateGovernor governor({10.0, 0.05, 0.25});
  const double full = 2.0;  // 0.5 fps at full size: the target needs a scale of sqrt(0.05)
  double now = 0.0;
  for (int frame = 0; frame < 40; ++frame) {
    governor.Changed(now);
    ASSERT_TRUE(governor.FrameDue(now));
    const double scale = governor.ScaleFor(now);
    const double seconds = FrameSeconds(full, scale);
    governor.Drawn(now, scale, seconds);
    now += seconds;
  }
  const double scale = governor.ScaleFor(now - 0.01);
  EXPECT_NEAR(scale, std::sqrt(0.1 / full), 0.01);
  EXPECT_NEAR(1.0 / FrameSeconds(full, scale), 10.0, 0.5);
  // At rest: one frame at full size, then nothing until the next change.
  now += 0.3;
  EXPECT_TRUE(governor.FrameDue(now));
  EXPECT_EQ(governor.ScaleFor(now), 1.0);
  governor.Drawn(now, 1.0, full);
  now += full;
  EXPECT_FALSE(governor.FrameDue(now));
  governor.Changed(now);
  EXPECT_TRUE(governor.FrameDue(now));
  EXPECT_LT(governor.ScaleFor(now), 0.5);  // moving again: the learned scale, at once
}

TEST(FrameRateGovernor, AFastRendererStaysAtFullSizeAndTheFloorHolds) {
  FrameRateGovernor fast({10.0, 0.125, 0.25});
  FrameRateGovernor slow({10.0, 0.125, 0.25});
  double now = 0.0;
  for (int frame = 0; frame < 30; ++frame) {
    fast.Changed(now);
    slow.Changed(now);
    fast.Drawn(now, fast.ScaleFor(now), FrameSeconds(0.02, fast.ScaleFor(now)));
    slow.Drawn(now, slow.ScaleFor(now), FrameSeconds(1000.0, slow.ScaleFor(now)));
    now += 0.05;
  }
  EXPECT_EQ(fast.ScaleFor(now), 1.0);
  EXPECT_EQ(slow.ScaleFor(now), 0.125);
  // No target: always full size; a zero-length frame changes nothing.
  FrameRateGovernor off({0.0, 0.125, 0.25});
  off.Changed(0.0);
  off.Drawn(0.0, 1.0, 5.0);
  EXPECT_EQ(off.ScaleFor(0.01), 1.0);
  slow.Drawn(now, 0.125, 0.0);
  EXPECT_EQ(slow.moving_scale(), 0.125);
}

}  // namespace
}  // namespace ulr
