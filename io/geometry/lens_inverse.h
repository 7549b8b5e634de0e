// Inverting a lens distortion map D: ideal normalized (x, y) -> distorted, for any
// camera model (COLMAP's, Agisoft's): one solver, so each model only writes D.
#pragma once

#include <functional>
#include <optional>

#include <Eigen/Core>

namespace ulr {

// Solves D(x) = target by damped Newton iteration (central-difference Jacobian,
// backtracking so the residual never grows: plain Newton can jump into the
// non-monotonic outer part of a polynomial lens and converge to a wrong preimage).
// Returns x once |D(x) - target| <= 1e-12 * max(1, |target|), or, when the iteration
// stalls at the rounding floor, once it is within 1e-9 * max(1, |target|) +
// `extra_acceptance` (for models with a seam, e.g. COLMAP's FOV); otherwise nullopt,
// with the residual reached in `residual_out` when given.
std::optional<Eigen::Vector2d> InvertLensMap(const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& distort,
                                             const Eigen::Vector2d& target, double extra_acceptance = 0.0,
                                             double* residual_out = nullptr);

}  // namespace ulr
