#include "render/lumigraph/blend_weights.h"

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
// Exactly render/shaders/lumigraph_weights.glsl, operation for operation.
float Log1pFloat(float x) {
  if (std::abs(x) < 0.05f) {
    return x * (1.0f + x * (-1.0f / 2.0f + x * (1.0f / 3.0f + x * (-1.0f / 4.0f + x * (1.0f / 5.0f +
           x * (-1.0f / 6.0f + x * (1.0f / 7.0f + x * (-1.0f / 8.0f))))))));
  }
  return std::log(1.0f + x);
}
float Expm1Float(float y) {
  if (std::abs(y) < 0.05f) {
    return y * (1.0f + y * (1.0f / 2.0f + y * (1.0f / 6.0f + y * (1.0f / 24.0f + y * (1.0f / 120.0f +
           y * (1.0f / 720.0f + y * (1.0f / 5040.0f)))))));
  }
  return std::exp(y) - 1.0f;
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
  if (!(theta > 0.0)) return 16.0;  // one view, or all at one place: Berrier et al.'s default
  // c^alpha = 1/2 at c = cos(theta): alpha = ln 2 / -ln cos(theta), with
  // -ln cos(theta) = -log1p(-(1 - cos theta)) and 1 - cos theta = 2 sin^2(theta / 2).
  const double h = 2.0 * std::pow(std::sin(0.5 * theta), 2.0);
  // Neighbours 90 degrees or more apart (a handful of views round the object): c <= 0
  // has no such alpha (log1p(-h) would be NaN); the flattest weight is the limit.
  if (h >= 1.0) return 1.0;
  const double alpha = std::log(2.0) / -std::log1p(-h);
  return std::clamp(alpha, 1.0, 10000.0);
}

}  // namespace ulr
