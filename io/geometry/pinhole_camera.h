// The undistorted pinhole camera every bundle view uses.
//
// Pixel convention (COLMAP's): the top-left corner of the image is (0, 0) and the
// centre of the top-left pixel is (0.5, 0.5). Camera frame: x right, y down, z forward.
#pragma once

#include <Eigen/Core>

namespace ulr {

struct PinholeCamera {
  int width = 0;    // pixels
  int height = 0;   // pixels
  double fx = 0.0;  // focal length, pixels
  double fy = 0.0;
  double cx = 0.0;  // principal point, pixels, in the convention above
  double cy = 0.0;

  // Pixel position of a point in the camera frame (z > 0).
  Eigen::Vector2d Project(const Eigen::Vector3d& x_in_cam) const {
    return {fx * x_in_cam.x() / x_in_cam.z() + cx, fy * x_in_cam.y() / x_in_cam.z() + cy};
  }
  // The ray through a pixel position, with z = 1.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const {
    return {(pixel.x() - cx) / fx, (pixel.y() - cy) / fy, 1.0};
  }
};

}  // namespace ulr
