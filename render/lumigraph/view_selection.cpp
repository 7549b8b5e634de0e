#include "render/lumigraph/view_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>

#include "render/lumigraph/blend_weights.h"

namespace ulr {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The half-angle of the cone the ball fills as seen from `from`: pi when `from` is in it.
double ConeHalfAngle(const TileBall& ball, const Eigen::Vector3d& from) {
  const double distance = (from - ball.center).norm();
  if (!(distance > ball.radius)) return kPi;
  return std::asin(ball.radius / distance);
}

// The angle between two vectors, stable at 0 and pi (atan2 of |u x v| and u . v).
double AngleBetween(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace

double OneMinusCosineOfAngle(double theta) {
  const double s = std::sin(0.5 * theta);
  return 2.0 * s * s;
}

AngleRange AngleRangeOverBall(const TileBall& ball, const Eigen::Vector3d& camera, const Eigen::Vector3d& eye) {
  const double slack = ConeHalfAngle(ball, camera) + ConeHalfAngle(ball, eye);
  const double at_center = AngleBetween(camera - ball.center, eye - ball.center);
  return {std::max(0.0, at_center - slack), std::min(kPi, at_center + slack)};
}

LogWeightRange ImprovedWeightRange(const AngleRange& angles, double alpha) {
  // The weight falls as the angle grows: its largest value at the smallest angle.
  const auto log_weight = [&](double theta) {
    return static_cast<double>(
        LogImprovedWeightReference(static_cast<long double>(OneMinusCosineOfAngle(theta)), static_cast<long double>(alpha)));
  };
  return {log_weight(angles.max), angles.min > 0.0 ? log_weight(angles.min) : kInfinity};
}

ViewSelection SelectViews(const std::vector<LogWeightRange>& ranges, double max_dropped_share) {
  const size_t n = ranges.size();
  // Terms scaled by the largest finite log either sum can hold (all <= 1, the largest 1).
  double scale = -kInfinity;
  bool certain_epipole = false;  // a view at the epipole over the whole tile: used alone
  for (const LogWeightRange& r : ranges) {
    if (std::isfinite(r.log_min)) scale = std::max(scale, r.log_min);
    if (std::isfinite(r.log_max)) scale = std::max(scale, r.log_max);
    certain_epipole = certain_epipole || r.log_min == kInfinity;
  }
  const auto term = [&](double log_w) { return std::isfinite(log_w) ? std::exp(log_w - scale) : 0.0; };
  // Dropped in the order of their largest possible weight: a prefix of `order`. The kept
  // views' guaranteed weight is then a suffix sum, taken from the small end (no
  // subtraction, so no rounding can overstate it).
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return ranges[a].log_max < ranges[b].log_max; });
  std::vector<double> kept_min(n + 1, 0.0);  // kept_min[j]: the views order[j..] guarantee
  for (size_t j = n; j-- > 0;) kept_min[j] = kept_min[j + 1] + term(ranges[order[j]].log_min);
  ViewSelection selection;
  double dropped_max = 0.0;
  size_t dropped = 0;
  // One view stays whatever: the renderer's fallback (the nearest view) needs one.
  for (; dropped + 1 < n; ++dropped) {
    const LogWeightRange& r = ranges[order[dropped]];
    if (r.log_max == kInfinity) break;  // may hold the epipole (and so may the rest, sorted)
    const double with = dropped_max + term(r.log_max);
    const double total = with + kept_min[dropped + 1];
    const double share = certain_epipole ? 0.0 : (total > 0.0 ? with / total : 1.0);
    // A view that cannot weigh anything anywhere on the tile costs nothing to drop; with
    // no budget nothing else goes (not even a weight that underflows beside the largest).
    if (r.log_max != -kInfinity && (!(max_dropped_share > 0.0) || !(share <= max_dropped_share))) break;
    dropped_max = with;
    if (r.log_max != -kInfinity) selection.dropped_share_bound = share;
  }
  if (dropped_max > 0.0) selection.log_dropped_weight = std::log(dropped_max) + scale;
  for (size_t j = dropped; j < n; ++j) selection.kept.push_back(order[j]);
  std::sort(selection.kept.begin(), selection.kept.end());
  return selection;
}

bool BallOutsideView(const TileBall& ball, const PinholeCamera& camera, const Rigid3& cam_from) {
  const Eigen::Vector3d x = cam_from * ball.center;
  const double r = ball.radius;
  if (x.z() + r <= 0.0) return true;
  // Inside the image is u in [0, W], v in [0, H]; each edge is a plane through the
  // centre, e.g. u >= 0 <=> fx x + cx z >= 0, whose unit normal gives the signed distance.
  const auto beyond = [&](const Eigen::Vector3d& inward) { return inward.dot(x) < -r * inward.norm(); };
  return beyond({camera.fx, 0.0, camera.cx}) || beyond({-camera.fx, 0.0, camera.width - camera.cx}) ||
         beyond({0.0, camera.fy, camera.cy}) || beyond({0.0, -camera.fy, camera.height - camera.cy});
}

std::vector<uint32_t> KNearestCandidates(const std::vector<AngleRange>& angles, int k) {
  std::vector<uint32_t> all(angles.size());
  std::iota(all.begin(), all.end(), 0u);
  if (k <= 0 || static_cast<size_t>(k) >= angles.size()) return all;
  std::vector<double> largest;
  largest.reserve(angles.size());
  for (const AngleRange& a : angles) largest.push_back(a.max);
  std::nth_element(largest.begin(), largest.begin() + (k - 1), largest.end());
  const double kth = largest[static_cast<size_t>(k - 1)];
  std::vector<uint32_t> candidates;
  for (uint32_t i = 0; i < angles.size(); ++i) {
    if (angles[i].min <= kth) candidates.push_back(i);
  }
  return candidates;
}

}  // namespace ulr
