#include "render/blend_weights.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ulr {

long double LogImprovedWeightReference(long double h, long double alpha) {
  if (h >= 1.0L) return -std::numeric_limits<long double>::infinity();
  if (h <= 0.0L) return std::numeric_limits<long double>::infinity();
  const long double a_log_c = alpha * std::log1p(-h);
  return a_log_c - std::log(-std::expm1(a_log_c));
}

namespace {
// GLSL has neither log1p nor expm1: the shader uses these, and so do we here. Both are
// Kahan/Goldberg's tricks: the rounding of 1 + x (or of exp(y)) cancels out, leaving a
// few ulps of error in single precision.
float Log1pFloat(float x) {
  const float u = 1.0f + x;
  if (u == 1.0f) return x;
  return std::log(u) * (x / (u - 1.0f));
}
float Expm1Float(float y) {
  const float u = std::exp(y);
  if (u == 1.0f) return y;
  const float um1 = u - 1.0f;
  if (um1 == -1.0f) return -1.0f;
  return um1 * (y / std::log(u));
}
}  // namespace

float LogImprovedWeightFloat(float h, float alpha) {
  if (h >= 1.0f) return -std::numeric_limits<float>::infinity();
  if (h <= 0.0f) return std::numeric_limits<float>::infinity();
  const float a_log_c = alpha * Log1pFloat(-h);
  return a_log_c - std::log(-Expm1Float(a_log_c));
}

double OneMinusCosine(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return 0.5 * (u - v).squaredNorm();
}

double MedianNeighbourAngle(const std::vector<Eigen::Vector3d>& centers,
                            const Eigen::Vector3d& scene_center) {
  if (centers.size() < 2) return 0.0;
  std::vector<Eigen::Vector3d> directions;
  for (const Eigen::Vector3d& c : centers) directions.push_back((c - scene_center).normalized());
  std::vector<double> nearest;
  for (size_t i = 0; i < directions.size(); ++i) {
    double best = 4.0;
    for (size_t j = 0; j < directions.size(); ++j) {
      if (i != j) best = std::min(best, OneMinusCosine(directions[i], directions[j]));
    }
    // angle = 2 asin(|u - v| / 2), stable for small angles
    nearest.push_back(2.0 * std::asin(std::min(1.0, std::sqrt(2.0 * best) / 2.0)));
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

double AutoAlpha(const std::vector<Eigen::Vector3d>& centers, const Eigen::Vector3d& scene_center) {
  const double theta = MedianNeighbourAngle(centers, scene_center);
  if (!(theta > 0.0)) return 16.0;  // one view, or all at one place: the seed paper's default
  // c^alpha = 1/2 at c = cos(theta): alpha = ln 2 / -ln cos(theta), with
  // -ln cos(theta) = -log1p(-(1 - cos theta)) and 1 - cos theta = 2 sin^2(theta / 2).
  const double h = 2.0 * std::pow(std::sin(0.5 * theta), 2.0);
  const double alpha = std::log(2.0) / -std::log1p(-h);
  return std::clamp(alpha, 1.0, 10000.0);
}

}  // namespace ulr
