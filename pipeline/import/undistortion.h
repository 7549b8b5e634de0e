// Undistortion: photos through any lens model (COLMAP's, Agisoft's) -> ideal pinhole
// images, with exact per-pixel maps (each undistorted pixel centre's ray, distorted by
// the model) resampled by OpenCV. The same maps carry masks (nearest neighbour).
#pragma once

#include <functional>

#include "io/agisoft/agisoft_camera.h"
#include "io/geometry/camera_model.h"
#include "io/geometry/pinhole_camera.h"
#include "io/image/image.h"

namespace ulr {

// A photo's lens: where a camera-frame point lands in the photo (pixels, COLMAP's
// convention), and the pinhole camera its undistorted image gets at full size (the
// lens's own focal lengths and principal point).
struct Lens {
  std::function<Eigen::Vector2d(const Eigen::Vector3d&)> image_from_camera;
  PinholeCamera ideal;  // also gives the photo's size
};
Lens LensOf(const CameraIntrinsics& camera);
Lens LensOf(const AgisoftCalibration& calibration);  // skew (b2) is removed by the maps

// The pinhole camera an undistorted photo gets: the lens's ideal camera, scaled so the
// longest side is at most `max_size` (0 = no limit). Rays outside the lens's image
// come out black (and masked out).
PinholeCamera UndistortedCamera(const Lens& lens, int max_size = 0);
PinholeCamera UndistortedCamera(const CameraIntrinsics& distorted, int max_size = 0);

class Undistorter {
 public:
  Undistorter(const Lens& distorted, const PinholeCamera& undistorted);
  Undistorter(const CameraIntrinsics& distorted, const PinholeCamera& undistorted)
      : Undistorter(LensOf(distorted), undistorted) {}
  // RGB(A) photo of the distorted camera's size -> the undistorted camera's size.
  // Throws ulr::Error if the photo's size differs from the camera's.
  Image UndistortPhoto(const Image& photo) const;
  Image UndistortMask(const Image& mask) const;
  // 1 where the undistorted pixel's ray lands inside the distorted image, else 0.
  const Image& valid() const { return valid_; }

 private:
  int distorted_width_, distorted_height_;
  PinholeCamera undistorted_;
  std::vector<float> map_x_, map_y_;  // OpenCV pixel coordinates (centres at integers)
  Image valid_;
};

}  // namespace ulr
