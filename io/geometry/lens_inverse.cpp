#include "io/geometry/lens_inverse.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace ulr {

std::optional<Eigen::Vector2d> InvertLensMap(const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& distort,
                                             const Eigen::Vector2d& target, double extra_acceptance,
                                             double* residual_out) {
  // Two tolerances: `kTolerance` is the goal, reached in a few iterations for smooth
  // models; `kAcceptance` bounds what else is accepted when the iteration stalls at
  // the rounding floor.
  constexpr int kMaxIterations = 100;
  constexpr int kMaxHalvings = 40;
  constexpr double kTolerance = 1e-12;
  constexpr double kAcceptance = 1e-9;
  constexpr double kRelStep = 1e-6;
  if (!target.allFinite()) return std::nullopt;
  const double scale = std::max(1.0, target.cwiseAbs().maxCoeff());
  const double tolerance = kTolerance * scale;
  const double acceptance = kAcceptance * scale + extra_acceptance;

  auto residual_of = [&](const Eigen::Vector2d& x) { return Eigen::Vector2d(distort(x) - target); };
  // NaN compares false everywhere below, so a NaN residual is never "better".
  auto norm_of = [](const Eigen::Vector2d& r) { return r.cwiseAbs().maxCoeff(); };

  Eigen::Vector2d x = target;
  Eigen::Vector2d residual = residual_of(x);
  double error = norm_of(residual);
  for (int iteration = 0; iteration < kMaxIterations && !(error <= tolerance); ++iteration) {
    Eigen::Matrix2d jacobian;
    for (int i = 0; i < 2; ++i) {
      const double h = kRelStep * std::max(1.0, std::abs(x[i]));
      Eigen::Vector2d forward = x;
      Eigen::Vector2d backward = x;
      forward[i] += h;
      backward[i] -= h;
      jacobian.col(i) = (distort(forward) - distort(backward)) / (2.0 * h);
    }
    // A singular Jacobian (fold of the lens polynomial) falls back to a fixed-point
    // step; the line search keeps it safe.
    Eigen::Vector2d step = residual;
    const double det = jacobian.determinant();
    if (std::isfinite(det) && std::abs(det) > 1e-12) step = jacobian.inverse() * residual;

    bool improved = false;
    double t = 1.0;
    for (int halving = 0; halving < kMaxHalvings; ++halving, t *= 0.5) {
      const Eigen::Vector2d x_try = x - t * step;
      const Eigen::Vector2d residual_try = residual_of(x_try);
      const double error_try = norm_of(residual_try);
      if (error_try < error) {
        x = x_try;
        residual = residual_try;
        error = error_try;
        improved = true;
        break;
      }
    }
    if (!improved) break;  // at the rounding floor, or stuck: judged below
  }
  if (residual_out) *residual_out = error;
  if (error <= acceptance) return x;
  return std::nullopt;
}

}  // namespace ulr
