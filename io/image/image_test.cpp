#include "io/image/image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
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

// A PNG that is only a header declaring `width` x `height` (and a token IDAT): what a
// decompression bomb shows a reader before its first pixel.
void WritePngHeaderOnly(const fs::path& file, uint32_t width, uint32_t height) {
  const auto crc32 = [](const std::string& bytes) {
    uint32_t crc = 0xffffffffu;
    for (const unsigned char b : bytes) {
      crc ^= b;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
  };
  const auto be32 = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(static_cast<uint32_t>(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};  // 8-bit grey
  std::ofstream(file, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", ihdr)
                                        << chunk("IDAT", std::string(8, '\0')) << chunk("IEND", "");
}

// Every reader checks the declared size against the pixel limit before decoding, and
// names the file, the size and the way to raise the limit.
TEST(Image, APixelLimitStopsDecompressionBombsBeforeDecoding) {
  testkit::TempDir tmp;
  EXPECT_GE(DefaultImagePixelLimit(), uint64_t{16} << 20);
  SetImagePixelLimit(100'000'000);
  WritePngHeaderOnly(tmp / "bomb.png", 20000, 20000);
  const auto error_of = [](const auto& read) {
    try {
      read();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (const std::string& message : {error_of([&] { ReadImageInfo(tmp / "bomb.png"); }),
                                     error_of([&] { ReadImage(tmp / "bomb.png"); }),
                                     error_of([&] { CheckImageDecodes(tmp / "bomb.png"); })}) {
    EXPECT_NE(message.find("bomb.png: declares 20000x20000 pixels (400.0 MP), more than the limit of 100.0 MP"),
              std::string::npos) << message;
    EXPECT_NE(message.find("--max-image-megapixels"), std::string::npos) << message;
  }
  // A genuine image under the limit reads; over a lowered limit it does not.
  WriteImage(tmp / "small.png", Gradient(64, 48, 3));
  EXPECT_EQ(ReadImage(tmp / "small.png").width, 64);
  SetImagePixelLimit(3000);
  EXPECT_THROW(ReadImageInfo(tmp / "small.png"), Error);
  SetImagePixelLimit(0);  // back to the default
  EXPECT_EQ(ImagePixelLimit(), DefaultImagePixelLimit());
  EXPECT_EQ(ReadImageInfo(tmp / "small.png").height, 48);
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
