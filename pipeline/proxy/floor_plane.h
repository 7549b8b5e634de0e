// The floor an object stands on (a turntable, a table, the backdrop behind a relief),
// found among the sparse points that are not on the object. Such points hide only what
// lies beyond the plane from the cameras, where the object is not, so they must not
// excuse a photo's vote against the space above them the way a stand in front of the
// object does (HullOcclusion): seen at a grazing angle, a floor point a few pixels from
// a voxel's projection lies nearer than it whenever the voxel is within a hand's width
// of the floor, and the hull would keep that whole band.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace ulr {

struct FloorPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, towards the cameras and the object
  double offset = 0.0;                                 // the plane: normal . x = offset
  double tolerance = 0.0;                              // points within this distance lie on it
  size_t inliers = 0;                                  // off-object points on it

  double Height(const Eigen::Vector3d& x) const { return normal.dot(x) - offset; }
  bool Holds(const Eigen::Vector3d& x) const { return std::abs(Height(x)) <= tolerance; }
};

struct FloorSearch {
  double tolerance_share = 0.01;  // on the plane: within this share of the object points' bounding-box diagonal
  double min_share = 0.3;         // the plane holds at least this share of the off-object points ...
  size_t min_points = 50;         // ... and at least this many
  double max_object_below = 0.01; // object points beyond the plane (away from the cameras), at most this share
  int trials = 400;               // RANSAC samples (a fixed seed: the same points give the same plane)
};

// The plane through the most `off_object` points (RANSAC on triples, then a least-squares
// fit to its inliers) if it is a floor: it holds enough of them, every camera centre lies
// on one side of it, beyond the tolerance, and the object's points on that side too (but
// for a small share). Empty otherwise: a stand, a hand or scattered room points.
std::optional<FloorPlane> FindFloor(const std::vector<Eigen::Vector3d>& object,
                                    const std::vector<Eigen::Vector3d>& off_object,
                                    const std::vector<Eigen::Vector3d>& cameras, const FloorSearch& search = {});

}  // namespace ulr
