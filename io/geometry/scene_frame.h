// The frame of the photographed object: its centre, size and up direction.
#pragma once

#include <Eigen/Core>

namespace ulr {

// Where the object is, in the local frame: what a viewer orbits and frames.
struct SceneFrame {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 1.0;  // bounding-sphere radius of the object, > 0
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // unit length
};

}  // namespace ulr
