#include "pipeline/synth/mask_errors.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace ulr {

namespace {

std::mt19937_64 MaskRng(uint64_t seed, size_t index, uint64_t stream) {
  std::seed_seq seq{seed, static_cast<uint64_t>(index), stream, uint64_t{0x6d61736b}};
  return std::mt19937_64(seq);
}

cv::Mat ToMat(const Image& mask) {
  cv::Mat m(mask.height, mask.width, CV_8U);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) m.at<uint8_t>(y, x) = mask.at(x, y, 0) > 0.5f ? 255 : 0;
  return m;
}

// A field in [-1, 1] that varies over about an eighth of the image: the wobble of a
// hand tracing an outline, not pixel noise.
cv::Mat SmoothNoise(int width, int height, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  cv::Mat coarse(10, 10, CV_32F);
  for (int y = 0; y < coarse.rows; ++y)
    for (int x = 0; x < coarse.cols; ++x) coarse.at<float>(y, x) = u(rng);
  cv::Mat fine;
  cv::resize(coarse, fine, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  return cv::max(cv::min(fine, 1.0f), -1.0f);
}

// A random outline pixel in the lower half of the object's bounding box: a cut made
// where a stand or a shadow confused whoever drew the mask.
bool PickCutCentre(const cv::Mat& object, std::mt19937_64& rng, cv::Point* centre) {
  const cv::Rect box = cv::boundingRect(object);
  cv::Mat eroded;
  cv::erode(object, eroded, cv::Mat());
  std::vector<cv::Point> outline;
  for (int y = box.y + box.height / 2; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (object.at<uint8_t>(y, x) && !eroded.at<uint8_t>(y, x)) outline.emplace_back(x, y);
    }
  if (outline.empty()) return false;
  *centre = outline[std::uniform_int_distribution<size_t>(0, outline.size() - 1)(rng)];
  return true;
}

}  // namespace

MaskError DrawMaskError(uint64_t seed, size_t index, int width) {
  std::mt19937_64 rng = MaskRng(seed, index, 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MaskError e;
  e.offset_px = u(rng) * std::max(2.0, 0.006 * width);
  e.jitter_px = (0.75 + 0.25 * u(rng)) * std::max(1.0, 0.003 * width);
  // Exactly one photo in ten, so that even a small capture has its bad masks.
  if ((index + seed) % 10 == 0) e.cut_radius_px = -1;  // sized once the object is seen
  e.pattern = rng();
  return e;
}

Image ApplyMaskError(const Image& mask, MaskError& error) {
  std::mt19937_64 rng = MaskRng(error.pattern, 0, 2);
  cv::Mat object = ToMat(mask);
  const int area = cv::countNonZero(object);
  if (area == 0) return mask;

  // Offset and wobble together: blur the outline into a ramp, shift the level where it
  // is cut. A Gaussian of sigma s has slope 1 / (sqrt(2 pi) s) at its edge, so a level
  // change of d * slope moves the outline by d pixels.
  const double sigma = std::max(2.0, std::abs(error.offset_px) + error.jitter_px);
  cv::Mat ramp;
  object.convertTo(ramp, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(ramp, ramp, cv::Size(0, 0), sigma);
  const float slope = static_cast<float>(1.0 / (std::sqrt(2.0 * std::numbers::pi) * sigma));
  const cv::Mat wobble = SmoothNoise(mask.width, mask.height, rng);
  cv::Mat level = ramp + (static_cast<float>(error.offset_px) + static_cast<float>(error.jitter_px) * wobble) * slope;
  cv::Mat drawn = level > 0.5f;

  if (error.cut_radius_px != 0) {
    cv::Point centre;
    if (PickCutCentre(object, rng, &centre)) {
      error.cut_radius_px = 0.25 * std::sqrt(static_cast<double>(area));
      error.cut_x = centre.x + 0.5;
      error.cut_y = centre.y + 0.5;
      cv::circle(drawn, centre, static_cast<int>(std::lround(error.cut_radius_px)), cv::Scalar(0), cv::FILLED);
    } else {
      error.cut_radius_px = 0;
    }
  }
  Image out(mask.width, mask.height, 1);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) out.at(x, y, 0) = drawn.at<uint8_t>(y, x) ? 1.0f : 0.0f;
  return out;
}

}  // namespace ulr
