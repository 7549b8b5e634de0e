#include "pipeline/import/undistortion.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "io/core/error.h"

namespace ulr {

Lens LensOf(const CameraIntrinsics& camera) {
  return {[camera](const Eigen::Vector3d& x) { return ImageFromCamera(camera, x); },
          PinholeOf(camera)};
}

Lens LensOf(const AgisoftCalibration& c) {
  return {[c](const Eigen::Vector3d& x) { return AgisoftImageFromCamera(c, x); },
          {c.width, c.height, c.f + c.b1, c.f, 0.5 * c.width + c.cx, 0.5 * c.height + c.cy}};
}

PinholeCamera UndistortedCamera(const CameraIntrinsics& distorted, int max_size) {
  return UndistortedCamera(LensOf(distorted), max_size);
}

PinholeCamera UndistortedCamera(const Lens& lens, int max_size) {
  PinholeCamera c = lens.ideal;
  if (max_size > 0 && std::max(c.width, c.height) > max_size) {
    const double s = static_cast<double>(max_size) / std::max(c.width, c.height);
    const int w = std::max(1, static_cast<int>(std::lround(c.width * s)));
    const int h = std::max(1, static_cast<int>(std::lround(c.height * s)));
    // Scale about the image corner (COLMAP convention): exact for the pixel grid.
    c = {w, h, c.fx * w / c.width, c.fy * h / c.height, c.cx * w / c.width, c.cy * h / c.height};
  }
  return c;
}

Undistorter::Undistorter(const Lens& distorted, const PinholeCamera& undistorted)
    : distorted_width_(distorted.ideal.width), distorted_height_(distorted.ideal.height),
      undistorted_(undistorted), valid_(undistorted.width, undistorted.height, 1) {
  const int w = undistorted.width, h = undistorted.height;
  map_x_.resize(static_cast<size_t>(w) * h);
  map_y_.resize(map_x_.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // The undistorted pixel centre's ray, through the lens model, to the photo.
      const Eigen::Vector3d ray = undistorted.Unproject({x + 0.5, y + 0.5});
      const Eigen::Vector2d pixel = distorted.image_from_camera(ray);
      const size_t i = static_cast<size_t>(y) * w + x;
      map_x_[i] = static_cast<float>(pixel.x() - 0.5);  // OpenCV: centres at integers
      map_y_[i] = static_cast<float>(pixel.y() - 0.5);
      const bool inside = std::isfinite(pixel.x()) && std::isfinite(pixel.y()) && pixel.x() >= 0 &&
                          pixel.y() >= 0 && pixel.x() <= distorted_width_ && pixel.y() <= distorted_height_;
      valid_.at(x, y, 0) = inside ? 1.0f : 0.0f;
    }
  }
}

namespace {

Image Remap(const Image& in, const std::vector<float>& map_x, const std::vector<float>& map_y,
            int width, int height, int interpolation) {
  const cv::Mat source(in.height, in.width, CV_32FC(in.channels), const_cast<float*>(in.data.data()));
  const cv::Mat mx(height, width, CV_32F, const_cast<float*>(map_x.data()));
  const cv::Mat my(height, width, CV_32F, const_cast<float*>(map_y.data()));
  Image out(width, height, in.channels);
  cv::Mat target(height, width, CV_32FC(in.channels), out.data.data());
  cv::remap(source, target, mx, my, interpolation, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

}  // namespace

Image Undistorter::UndistortPhoto(const Image& photo) const {
  if (photo.width != distorted_width_ || photo.height != distorted_height_) {
    throw Error(StrCat("undistort: photo is ", photo.width, "x", photo.height, " but its camera is ",
                       distorted_width_, "x", distorted_height_));
  }
  // Lanczos: sharp resampling of already band-limited photos.
  Image out = Remap(photo, map_x_, map_y_, undistorted_.width, undistorted_.height, cv::INTER_LANCZOS4);
  for (float& v : out.data) v = std::clamp(v, 0.0f, 1.0f);  // Lanczos rings past [0, 1]
  return out;
}

Image Undistorter::UndistortMask(const Image& mask) const {
  if (mask.width != distorted_width_ || mask.height != distorted_height_) {
    throw Error(StrCat("undistort: mask is ", mask.width, "x", mask.height, " but its camera is ", distorted_width_,
                       "x", distorted_height_));
  }
  Image out = Remap(mask, map_x_, map_y_, undistorted_.width, undistorted_.height, cv::INTER_NEAREST);
  for (size_t i = 0; i < out.data.size(); i += static_cast<size_t>(out.channels)) {
    if (valid_.data[i / static_cast<size_t>(out.channels)] == 0.0f) out.data[i] = 0.0f;
  }
  return out;
}

}  // namespace ulr
