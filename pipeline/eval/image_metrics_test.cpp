#include "pipeline/eval/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/core/error.h"

namespace ulr {
namespace {

// A textured test image in sRGB, values well inside (0, 1).
Image Texture(int width, int height) {
  Image image(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) {
        image.at(x, y, c) = static_cast<float>(0.35 + 0.25 * std::sin(0.21 * x + c) * std::cos(0.17 * y - c));
      }
    }
  }
  return image;
}

// `image` with each channel multiplied by gain[c] in linear light.
Image Gained(const Image& image, const Eigen::Vector3d& gain) {
  Image out = image;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        out.at(x, y, c) = LinearToSrgb(static_cast<float>(gain[c] * SrgbToLinear(image.at(x, y, c))));
      }
    }
  }
  return out;
}

// A reference photo exposed differently from the render costs the raw PSNR, not the
// matched one: the gain is found (render -> reference) and the other half scores as if
// the exposures agreed. Without a difference both agree.
TEST(ImageMetrics, TheMatchedScoreDoesNotChargeTheReferencesOwnExposure) {
  const Image render = Texture(96, 64);
  const Eigen::Vector3d gain(1.25, 0.9, 1.1);
  const Image reference = Gained(render, gain);
  const Image no_mask;
  EXPECT_LT(ScoreImage(reference, render, no_mask).psnr_db, 35.0);
  const MatchedScore matched = ScoreMatched(reference, render, no_mask);
  EXPECT_GT(matched.psnr_db, 45.0);  // 8-bit-free floats: only the sRGB round trip's rounding
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(matched.gain[c], gain[c], 0.01 * gain[c]);
  EXPECT_EQ(ScoreMatched(render, render, no_mask).psnr_db, 100.0);
  // Inside a mask: the pixels outside do not count, whatever they hold.
  Image mask(96, 64, 1, 0.0f), spoiled = render;
  for (int y = 8; y < 56; ++y)
    for (int x = 8; x < 88; ++x) mask.at(x, y, 0) = 1.0f;
  for (int c = 0; c < 3; ++c) spoiled.at(2, 2, c) = 1.0f;
  EXPECT_GT(ScoreMatched(reference, spoiled, mask).psnr_db, 45.0);
  // The fit never sees what it is scored on: a render wrong on the scored half alone
  // is charged in full.
  Image half_wrong = render;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x)
      if (((x / 16) + (y / 16)) % 2 == 1) half_wrong.at(x, y, 0) = 0.0f;
  EXPECT_LT(ScoreMatched(render, half_wrong, no_mask).psnr_db, 20.0);
  EXPECT_THROW(ScoreMatched(render, Texture(10, 10), no_mask), Error);
}

}  // namespace
}  // namespace ulr
