#include "pipeline/proxy/floor_plane.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

namespace ulr {
namespace {

// The plane through three points, or none when they are (nearly) on a line.
std::optional<FloorPlane> PlaneThrough(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double length = n.norm();
  // Relative to the triangle's size: a collinear triple has no plane.
  if (!(length > 1e-9 * (b - a).squaredNorm() + 1e-300)) return std::nullopt;
  FloorPlane plane;
  plane.normal = n / length;
  plane.offset = plane.normal.dot(a);
  return plane;
}

std::vector<size_t> Inliers(const FloorPlane& plane, const std::vector<Eigen::Vector3d>& points) {
  std::vector<size_t> in;
  for (size_t i = 0; i < points.size(); ++i) {
    if (plane.Holds(points[i])) in.push_back(i);
  }
  return in;
}

// The least-squares plane of the chosen points: through their centroid, normal along
// the covariance's least eigenvector (centred first, so that far-off coordinates do not
// cancel). The normal keeps `plane`'s side.
FloorPlane Refit(const FloorPlane& plane, const std::vector<Eigen::Vector3d>& points, const std::vector<size_t>& in) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const size_t i : in) centroid += points[i];
  centroid /= static_cast<double>(in.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const size_t i : in) covariance += (points[i] - centroid) * (points[i] - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  FloorPlane fit = plane;
  fit.normal = eigen.eigenvectors().col(0);
  if (fit.normal.dot(plane.normal) < 0) fit.normal = -fit.normal;
  fit.offset = fit.normal.dot(centroid);
  return fit;
}

// Turns the plane's normal towards the cameras; false when they are not all on one side.
bool FaceTheCameras(FloorPlane& plane, const std::vector<Eigen::Vector3d>& cameras) {
  if (cameras.empty()) return false;
  if (plane.Height(cameras.front()) < 0) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  return std::all_of(cameras.begin(), cameras.end(),
                     [&](const Eigen::Vector3d& c) { return plane.Height(c) > plane.tolerance; });
}

}  // namespace

std::optional<FloorPlane> FindFloor(const std::vector<Eigen::Vector3d>& object,
                                    const std::vector<Eigen::Vector3d>& off_object,
                                    const std::vector<Eigen::Vector3d>& cameras, const FloorSearch& search) {
  if (object.empty() || off_object.size() < std::max<size_t>(3, search.min_points)) return std::nullopt;
  Eigen::Vector3d lo = object.front(), hi = lo;
  for (const Eigen::Vector3d& x : object) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double tolerance = search.tolerance_share * (hi - lo).norm();
  if (!(tolerance > 0)) return std::nullopt;

  std::mt19937_64 random(1);
  std::uniform_int_distribution<size_t> pick(0, off_object.size() - 1);
  std::optional<FloorPlane> best;
  size_t best_count = 0;
  for (int trial = 0; trial < search.trials; ++trial) {
    std::optional<FloorPlane> plane = PlaneThrough(off_object[pick(random)], off_object[pick(random)], off_object[pick(random)]);
    if (!plane) continue;
    plane->tolerance = tolerance;
    const size_t count = Inliers(*plane, off_object).size();
    if (count > best_count) {
      best_count = count;
      best = plane;
    }
  }
  if (!best) return std::nullopt;
  FloorPlane floor = Refit(*best, off_object, Inliers(*best, off_object));
  floor.inliers = Inliers(floor, off_object).size();
  const double needed = std::max(static_cast<double>(search.min_points), search.min_share * static_cast<double>(off_object.size()));
  if (static_cast<double>(floor.inliers) < needed || !FaceTheCameras(floor, cameras)) return std::nullopt;
  const auto below = std::count_if(object.begin(), object.end(),
                                   [&](const Eigen::Vector3d& x) { return floor.Height(x) < -floor.tolerance; });
  if (static_cast<double>(below) > search.max_object_below * static_cast<double>(object.size())) return std::nullopt;
  return floor;
}

}  // namespace ulr
