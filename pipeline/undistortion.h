// Undistortion: photos through any COLMAP camera model -> ideal pinhole images, with
// exact per-pixel maps (each undistorted pixel centre's ray, distorted by the model)
// resampled by OpenCV. The same maps carry masks (nearest neighbour).
#pragma once

#include "io/camera_model.h"
#include "io/image.h"
#include "io/pinhole_camera.h"

namespace ulr {

// The pinhole camera an undistorted photo gets: the distorted camera's focal lengths
// and principal point, its size, scaled so the longest side is at most `max_size`
// (0 = no limit). Rays outside the lens's image come out black (and masked out).
PinholeCamera UndistortedCamera(const CameraIntrinsics& distorted, int max_size = 0);

class Undistorter {
 public:
  Undistorter(const CameraIntrinsics& distorted, const PinholeCamera& undistorted);
  // RGB(A) photo of the distorted camera's size -> the undistorted camera's size.
  // Throws ulr::Error if the photo's size differs from the camera's.
  Image UndistortPhoto(const Image& photo) const;
  Image UndistortMask(const Image& mask) const;
  // 1 where the undistorted pixel's ray lands inside the distorted image, else 0.
  const Image& valid() const { return valid_; }

 private:
  CameraIntrinsics distorted_;
  PinholeCamera undistorted_;
  std::vector<float> map_x_, map_y_;  // OpenCV pixel coordinates (centres at integers)
  Image valid_;
};

}  // namespace ulr
