#include "io/image/image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include "io/core/error.h"
#include "tests/file_size_limit.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

Image Gradient(int width, int height, int channels) {
  Image image(width, height, channels);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = static_cast<float>((x * 7 + y * 13 + c * 71) % 256) / 255.0f;
  return image;
}

// Values that no codec compresses much, so the file is about as big as the pixels.
Image Noise(int width, int height, int channels) {
  Image image(width, height, channels);
  uint32_t state = 12345;
  for (float& v : image.data) {
    state = state * 1664525u + 1013904223u;
    v = static_cast<float>(state >> 8) / 16777216.0f;
  }
  return image;
}

float MaxDifference(const Image& a, const Image& b) {
  if (a.data.size() != b.data.size()) return INFINITY;
  float worst = 0.0f;
  for (size_t i = 0; i < a.data.size(); ++i) worst = std::max(worst, std::abs(a.data[i] - b.data[i]));
  return worst;
}

size_t EntriesIn(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(Image, PngAndExrRoundTripExactly) {
  testkit::TempDir tmp;
  const Image rgb = Gradient(37, 21, 3);
  WriteImage(tmp / "a.png", rgb);
  EXPECT_LT(MaxDifference(ReadImage(tmp / "a.png"), rgb), 1e-6f);  // every value is k/255
  const Image linear = Gradient(16, 9, 4);
  WriteImage(tmp / "a.exr", linear, PixelDepth::kFloat32);
  EXPECT_EQ(MaxDifference(ReadImage(tmp / "a.exr"), linear), 0.0f);
  EXPECT_EQ(EntriesIn(tmp.path()), 2u);  // no staging files left
}

TEST(Image, AFullDiskIsAnErrorNamingTheFileAndKeepsTheOldOne) {
  testkit::TempDir tmp;
  WriteImage(tmp / "frame.png", Gradient(8, 8, 3));
  for (const char* name : {"frame.png", "frame.exr"}) {
    std::string message;
    {
      const testkit::FileSizeLimit limit(16 * 1024);
      try {
        WriteImage(tmp / name, Noise(256, 256, 4), PixelDepth::kFloat32);
      } catch (const Error& e) {
        message = e.what();
      }
    }
    EXPECT_NE(message.find((tmp / name).string()), std::string::npos) << name << ": " << message;
  }
  EXPECT_LT(MaxDifference(ReadImage(tmp / "frame.png"), Gradient(8, 8, 3)), 1e-6f);
  EXPECT_FALSE(fs::exists(tmp / "frame.exr"));
  EXPECT_EQ(EntriesIn(tmp.path()), 1u);
}

}  // namespace
}  // namespace ulr
