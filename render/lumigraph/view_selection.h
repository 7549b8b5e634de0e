// Which source views can matter over a tile of the output, with a proof: the maths of
// view selection, GL-free so that tests check it against brute force.
//
// A tile's visible surface points P lie in a ball (centre b, radius r: the tile's
// bounding box from the depth pre-pass). The improved weight of view i at P depends on
// the angle theta(P) between the directions from P to the view's centre C and to the
// viewer D. Seen from C, the ball subtends a cone of half-angle asin(r / |C - b|), so the
// direction P -> C is within that of b -> C (likewise for D), and by the triangle
// inequality on the sphere
//     theta(b) - dC - dD  <=  theta(P)  <=  theta(b) + dC + dD,
//     dC = asin(r / |C - b|), dD = asin(r / |D - b|)   (pi when C or D is in the ball).
// The weight falls as the angle grows, so the angle range gives the weight's range over
// the tile. A view is dropped only while the dropped views' largest possible share of a
// pixel's weight, sum(max dropped) / (sum(max dropped) + sum(min kept)), stays within the
// budget: the true share at every P of the tile is at most that (it rises with the
// dropped weight and falls with the kept). The renderer's other factors (border fade,
// mask alpha, occlusion) only lower a weight: they lower a dropped view's, which keeps
// the bound, and may lower a kept view's at a pixel, which each pixel checks itself.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"

namespace ulr {

// Points of one output tile: within `radius` of `center` (local frame).
struct TileBall {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// The angle between P -> camera and P -> eye over the ball, radians in [0, pi].
struct AngleRange {
  double min = 0.0;
  double max = 0.0;
};
AngleRange AngleRangeOverBall(const TileBall& ball, const Eigen::Vector3d& camera, const Eigen::Vector3d& eye);

// The improved weight's logarithm over the ball (blend_weights.h's reference formula at
// the range's ends): log_max = +infinity where the range reaches 0 (the tile may hold the
// epipole), log_min = -infinity where it reaches pi/2 (the view may see P from behind).
struct LogWeightRange {
  double log_min = 0.0;
  double log_max = 0.0;
};
LogWeightRange ImprovedWeightRange(const AngleRange& angles, double alpha);

// 1 - cos(theta) without cancellation near 0: 2 sin^2(theta / 2).
double OneMinusCosineOfAngle(double theta);

struct ViewSelection {
  std::vector<uint32_t> kept;       // indices into the ranges, ascending
  double dropped_share_bound = 0.0; // the largest share of any tile pixel's weight the dropped views can carry
  // log of the sum of the dropped views' largest possible weights (-infinity: none
  // with any weight). A pixel that knows its kept views' actual weight K bounds its
  // own dropped share by D / (D + K) with D = exp(this).
  double log_dropped_weight = -std::numeric_limits<double>::infinity();
};

// Drops the views with the smallest largest-possible weight while the dropped share's
// bound stays within `max_dropped_share` (0: only views that cannot weigh anything, a
// range entirely beyond pi/2, are dropped). A view that may hold the epipole
// (log_max = +infinity) is never dropped, nor the last view. Sums are taken in the log domain (scaled by
// the largest finite term), so alpha up to 1e4 neither overflows nor underflows.
ViewSelection SelectViews(const std::vector<LogWeightRange>& ranges, double max_dropped_share);

// True when no point of the ball can be seen by the camera: the ball lies wholly behind
// it or beyond one of the four planes through its centre and its image's edges
// (cam_from: the frame the ball is in to the camera's). Such a view has no weight.
bool BallOutsideView(const TileBall& ball, const PinholeCamera& camera, const Rigid3& cam_from);

// Buehler et al.'s k nearest over the tile: every view that can be among the k nearest
// at some P, i.e. whose smallest angle is within the k-th smallest largest angle (the
// k views with the smallest largest angles are nearer than that everywhere).
std::vector<uint32_t> KNearestCandidates(const std::vector<AngleRange>& angles, int k);

}  // namespace ulr
