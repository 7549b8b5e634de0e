#include "pipeline/eval/image_metrics.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "io/core/error.h"

namespace ulr {
namespace {

cv::Mat Channel(const Image& image, int c) {
  cv::Mat m(image.height, image.width, CV_64F);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) m.at<double>(y, x) = image.at(x, y, std::min(c, image.channels - 1));
  }
  return m;
}

// SSIM map with the standard 11x11 Gaussian window (sigma 1.5), K1 = 0.01, K2 = 0.03, L = 1.
cv::Mat SsimMap(const cv::Mat& a, const cv::Mat& b) {
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  const auto blur = [](const cv::Mat& m) {
    cv::Mat out;
    cv::GaussianBlur(m, out, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REFLECT);
    return out;
  };
  const cv::Mat mu_a = blur(a), mu_b = blur(b);
  const cv::Mat mu_a2 = mu_a.mul(mu_a), mu_b2 = mu_b.mul(mu_b), mu_ab = mu_a.mul(mu_b);
  const cv::Mat var_a = blur(a.mul(a)) - mu_a2;
  const cv::Mat var_b = blur(b.mul(b)) - mu_b2;
  const cv::Mat cov = blur(a.mul(b)) - mu_ab;
  cv::Mat numerator = (2 * mu_ab + c1).mul(2 * cov + c2);
  cv::Mat denominator = (mu_a2 + mu_b2 + c1).mul(var_a + var_b + c2);
  cv::Mat map;
  cv::divide(numerator, denominator, map);  // denominators >= c1 * c2 > 0
  return map;
}

}  // namespace

namespace {

// The sizes checked, then the squared error over the mask's pixels and their count.
struct MaskedError {
  double squared = 0.0;
  size_t count = 0;
  double Psnr() const {
    const double mse = squared / (3.0 * static_cast<double>(count));
    return mse <= 1e-10 ? 100.0 : -10.0 * std::log10(mse);
  }
};

bool Scored(const Image& mask, int x, int y) { return mask.empty() || mask.at(x, y, 0) > 0.5f; }

// Throws unless the images have one size and the mask (if any) theirs.
void CheckComparable(const Image& reference, const Image& test, const Image& mask) {
  if (reference.width != test.width || reference.height != test.height) {
    throw Error(StrCat("cannot compare a ", reference.width, "x", reference.height, " image with a ",
                       test.width, "x", test.height, " one"));
  }
  if (!mask.empty() && (mask.width != reference.width || mask.height != reference.height)) {
    throw Error(StrCat("the mask is ", mask.width, "x", mask.height, " but the image is ", reference.width, "x",
                       reference.height));
  }
}

MaskedError SquaredErrorInMask(const Image& reference, const Image& test, const Image& mask) {
  CheckComparable(reference, test, mask);
  MaskedError e;
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      if (!Scored(mask, x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = reference.at(x, y, std::min(c, reference.channels - 1)) -
                         test.at(x, y, std::min(c, test.channels - 1));
        e.squared += d * d;
      }
      ++e.count;
    }
  }
  if (e.count == 0) throw Error("the mask selects no pixels to score");
  return e;
}

}  // namespace

MatchedScore ScoreMatched(const Image& reference, const Image& test, const Image& mask) {
  CheckComparable(reference, test, mask);
  constexpr int kBlock = 16;
  const auto fit_half = [](int x, int y) { return ((x / kBlock) + (y / kBlock)) % 2 == 0; };
  const auto channel = [](const Image& image, int x, int y, int c) {
    return static_cast<double>(SrgbToLinear(image.at(x, y, std::min(c, image.channels - 1))));
  };
  Eigen::Vector3d cross = Eigen::Vector3d::Zero(), power = Eigen::Vector3d::Zero();
  size_t fitted = 0;
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      if (!Scored(mask, x, y) || !fit_half(x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double t = channel(test, x, y, c);
        cross[c] += channel(reference, x, y, c) * t;
        power[c] += t * t;
      }
      ++fitted;
    }
  }
  MatchedScore out;
  // A channel the render leaves black says nothing of its gain: 1. Gains beyond 16x are
  // not an exposure but a failed render; they are held there.
  for (int c = 0; c < 3; ++c) out.gain[c] = power[c] > 1e-12 ? std::clamp(cross[c] / power[c], 1.0 / 16, 16.0) : 1.0;
  double squared = 0.0;
  size_t scored = 0;
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      if (!Scored(mask, x, y) || fit_half(x, y)) continue;
      for (int c = 0; c < 3; ++c) {
        const double matched = LinearToSrgb(static_cast<float>(std::min(1.0, out.gain[c] * channel(test, x, y, c))));
        const double d = reference.at(x, y, std::min(c, reference.channels - 1)) - matched;
        squared += d * d;
      }
      ++scored;
    }
  }
  if (fitted == 0 || scored == 0) throw Error("the mask is too small to fit a gain on one half and score the other");
  const double mse = squared / (3.0 * static_cast<double>(scored));
  out.psnr_db = mse <= 1e-10 ? 100.0 : -10.0 * std::log10(mse);
  return out;
}

double PsnrInMask(const Image& reference, const Image& test, const Image& mask) {
  return SquaredErrorInMask(reference, test, mask).Psnr();
}

ImageScores ScoreImage(const Image& reference, const Image& test, const Image& mask) {
  const MaskedError error = SquaredErrorInMask(reference, test, mask);
  const size_t count = error.count;
  const auto scored = [&](int x, int y) { return Scored(mask, x, y); };
  ImageScores scores;
  scores.psnr_db = error.Psnr();
  scores.mask_fraction = static_cast<double>(count) / (static_cast<double>(reference.width) * reference.height);
  double ssim = 0.0;
  for (int c = 0; c < 3; ++c) {
    const cv::Mat map = SsimMap(Channel(reference, c), Channel(test, c));
    double sum = 0.0;
    for (int y = 0; y < reference.height; ++y) {
      for (int x = 0; x < reference.width; ++x) {
        if (scored(x, y)) sum += map.at<double>(y, x);
      }
    }
    ssim += sum / static_cast<double>(count);
  }
  scores.ssim = ssim / 3.0;
  return scores;
}

Image ErrorHeatMap(const Image& reference, const Image& test, double full_scale) {
  cv::Mat grey(reference.height, reference.width, CV_8U);
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      double e = 0.0;
      for (int c = 0; c < 3; ++c) {
        e += std::abs(reference.at(x, y, std::min(c, reference.channels - 1)) -
                      test.at(x, y, std::min(c, test.channels - 1)));
      }
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(e / 3.0 / full_scale, 0.0, 1.0) * 255.0 + 0.5);
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_INFERNO);
  Image out(reference.width, reference.height, 3);
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      const cv::Vec3b bgr = colour.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = bgr[2 - c] / 255.0f;
    }
  }
  return out;
}

Image SideBySide(const std::vector<const Image*>& images) {
  int width = 0, height = 0;
  for (const Image* image : images) {
    width += image->width;
    height = std::max(height, image->height);
  }
  Image out(width, height, 3);
  int x0 = 0;
  for (const Image* image : images) {
    for (int y = 0; y < image->height; ++y) {
      for (int x = 0; x < image->width; ++x) {
        for (int c = 0; c < 3; ++c) out.at(x0 + x, y, c) = image->at(x, y, std::min(c, image->channels - 1));
      }
    }
    x0 += image->width;
  }
  return out;
}

double MaskCoverage(const Image& rgba, const Image& mask) {
  if (rgba.width != mask.width || rgba.height != mask.height || rgba.channels != 4 || mask.channels < 1) {
    throw Error(StrCat("mask coverage: a ", rgba.width, "x", rgba.height, "x", rgba.channels, " render against a ",
                       mask.width, "x", mask.height, " mask"));
  }
  size_t object = 0, covered = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      if (!(mask.at(x, y, 0) > 0.5f)) continue;
      ++object;
      covered += rgba.at(x, y, 3) >= 0.5f;
    }
  return object ? static_cast<double>(covered) / static_cast<double>(object) : 1.0;
}

}  // namespace ulr
