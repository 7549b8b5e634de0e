// Reading a float image (an outline distance, a grey photo) between pixel centres, as
// the visual hull and the refinement both do.
#pragma once

#include <algorithm>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace ulr {

// Bilinear between pixel centres (COLMAP's convention: the centre of pixel (0, 0) is at
// (0.5, 0.5)), clamped at the border. `field` is CV_32F, one channel.
inline double SampleBilinear(const cv::Mat& field, const Eigen::Vector2d& pixel) {
  const double fx = std::clamp(pixel.x() - 0.5, 0.0, field.cols - 1.0), fy = std::clamp(pixel.y() - 0.5, 0.0, field.rows - 1.0);
  const int x0 = std::min(static_cast<int>(fx), std::max(0, field.cols - 2)), y0 = std::min(static_cast<int>(fy), std::max(0, field.rows - 2));
  const int x1 = std::min(x0 + 1, field.cols - 1), y1 = std::min(y0 + 1, field.rows - 1);
  const double ax = fx - x0, ay = fy - y0;
  const double top = (1 - ax) * field.at<float>(y0, x0) + ax * field.at<float>(y0, x1);
  const double bottom = (1 - ax) * field.at<float>(y1, x0) + ax * field.at<float>(y1, x1);
  return (1 - ay) * top + ay * bottom;
}

}  // namespace ulr
