#include "io/image/encoded_image.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/core/error.h"

namespace ulr {
namespace {

Image8 Gradient(int w, int h, int channels) {
  Image8 image{w, h, channels, {}};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) {
        image.pixels.push_back(static_cast<uint8_t>(128.0 + 90.0 * std::sin(0.11 * x + 0.07 * y + 1.3 * c)));
      }
    }
  }
  return image;
}

double Psnr(const Image8& a, const Image8& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) sum += std::pow(a.pixels[i] - b.pixels[i], 2.0);
  return 10.0 * std::log10(255.0 * 255.0 / std::max(sum / static_cast<double>(a.pixels.size()), 1e-12));
}

TEST(EncodedImage, PngIsExactAndJpegQualityTradesBytesForError) {
  const Image8 rgb = Gradient(96, 64, 3);
  const Image8 alpha = Gradient(96, 64, 1);
  const Image8 png = DecodeImageBytes(EncodePng(alpha, "mask"), "mask");
  EXPECT_EQ(png.pixels, alpha.pixels);
  const std::string high = EncodeJpeg(rgb, 95, "view"), low = EncodeJpeg(rgb, 40, "view");
  EXPECT_LT(low.size(), high.size());
  const Image8 high_back = DecodeImageBytes(high, "view"), low_back = DecodeImageBytes(low, "view");
  ASSERT_EQ(high_back.width, 96);
  ASSERT_EQ(high_back.channels, 3);
  EXPECT_GT(Psnr(rgb, high_back), Psnr(rgb, low_back));
  EXPECT_GT(Psnr(rgb, high_back), 30.0);
}

TEST(EncodedImage, BadInputIsAnErrorNamingIt) {
  EXPECT_THROW(EncodeJpeg(Gradient(8, 8, 3), 0, "view 3"), Error);
  EXPECT_THROW(EncodeJpeg(Image8{8, 8, 3, {}}, 90, "view 3"), Error);
  try {
    DecodeImageBytes("not an image at all", "views/0003.jpg");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("views/0003.jpg"), std::string::npos) << e.what();
  }
  const std::string jpeg = EncodeJpeg(Gradient(32, 32, 3), 90, "view");
  EXPECT_THROW(DecodeImageBytes(jpeg.substr(0, 40), "views/0004.jpg"), Error);
}

}  // namespace
}  // namespace ulr
