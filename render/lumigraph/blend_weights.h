// The blending weights of unstructured lumigraph rendering, on the CPU: the reference
// the shader (render/shaders/lumigraph.frag) is checked against, and the choice of alpha.
//
// Berrier et al.'s improved weight ("Improved Appearance Rendering for Photogrammetrically
// Acquired 3D Models", section IV):
//   w(c) = 1 / (1 - c^alpha) - 1 = c^alpha / (1 - c^alpha),   c = cos(angle), w = 0 for c <= 0.
// Evaluated as log w from h = 1 - c, computed from the half-angle as |u - v|^2 / 2 for
// unit vectors u, v (no cancellation near c = 1):
//   log w = alpha log(1 - h) - log(-expm1(alpha log(1 - h))).
// In the log domain no weight underflows at alpha = 1e4 and none overflows near the epipole.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ulr {

// log w for h = 1 - c in (0, 1); -infinity for h >= 1 (c <= 0); +infinity for h == 0
// (the epipole: the view must be used alone). Long double: the reference.
long double LogImprovedWeightReference(long double h, long double alpha);

// The same formula in single precision exactly as the shader evaluates it (same
// operations, same series cut-offs), for bounding the shader's error on the CPU.
float LogImprovedWeightFloat(float h, float alpha);

// 1 - cos(angle between unit vectors u and v), from the half-angle: |u - v|^2 / 2.
double OneMinusCosine(const Eigen::Vector3d& u_unit, const Eigen::Vector3d& v_unit);

// alpha from the capture's angular density (Berrier et al.: alpha "should depend on
// the sparsity of the dataset"). With theta the median angle between a source camera
// and its nearest neighbour, seen from the scene centre, alpha makes c^alpha = 1/2 at
// theta: a view one neighbour-spacing away gets weight 1, closer views dominate, and
// the result is clamped to [1, 10000].
double AutoAlpha(const std::vector<Eigen::Vector3d>& camera_centers, const Eigen::Vector3d& scene_center);

// The median nearest-neighbour angle used above, in radians.
double MedianNeighbourAngle(const std::vector<Eigen::Vector3d>& camera_centers,
                            const Eigen::Vector3d& scene_center);

}  // namespace ulr
