// The undistorted pinhole camera every bundle view uses.
//
// Pixel convention (COLMAP's): the top-left corner of the image is (0, 0) and the
// centre of the top-left pixel is (0.5, 0.5). Camera frame: x right, y down, z forward.
#pragma once

#include <algorithm>
#include <cmath>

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

// The camera with its image scaled by `scale` (width and height rounded, at least
// `min_side` pixels), focal lengths and principal point with it: the same view, fewer
// pixels. scale 1 returns it unchanged.
inline PinholeCamera ScaledCamera(const PinholeCamera& c, double scale, int min_side = 1) {
  if (scale == 1.0) return c;
  PinholeCamera s = c;
  s.width = std::max(min_side, static_cast<int>(std::lround(c.width * scale)));
  s.height = std::max(min_side, static_cast<int>(std::lround(c.height * scale)));
  const double sx = static_cast<double>(s.width) / c.width, sy = static_cast<double>(s.height) / c.height;
  s.fx *= sx;
  s.cx *= sx;
  s.fy *= sy;
  s.cy *= sy;
  return s;
}

}  // namespace ulr
