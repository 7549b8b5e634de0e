#include "io/image/image.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "io/core/error.h"
#include "tests/file_size_limit.h"
#include "tests/png_header.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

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

// Every reader checks the declared size against the pixel limit before decoding, and
// names the file, the size and the way to raise the limit.
TEST(Image, APixelLimitStopsDecompressionBombsBeforeDecoding) {
  testkit::TempDir tmp;
  EXPECT_GE(DefaultImagePixelLimit(), uint64_t{16} << 20);
  SetImagePixelLimit(100'000'000);
  testkit::WritePngHeaderOnly(tmp / "bomb.png", 20000, 20000);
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

std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Only the formats ulr uses are read, never OpenImageIO's fallback through every reader
// it has; among ours the content decides, so a photo with the wrong extension reads.
TEST(Image, OnlyUlrsFormatsAreReadAndTheContentPicksAmongThem) {
  testkit::TempDir tmp;
  WriteImage(tmp / "a.png", Gradient(37, 21, 3));
  fs::copy_file(tmp / "a.png", tmp / "really_a_png.jpg");
  fs::copy_file(tmp / "a.png", tmp / "LOUD.PNG");
  EXPECT_EQ(ReadImage(tmp / "really_a_png.jpg").width, 37);
  EXPECT_EQ(ReadImageInfo(tmp / "LOUD.PNG").height, 21);
  // A netpbm file (a format OpenImageIO reads, ulr does not) under our extension and its own.
  const std::string pgm = std::string("P5\n4 4\n255\n") + std::string(16, '\x80');
  testkit::WriteText(tmp / "pnm.png", pgm);
  testkit::WriteText(tmp / "pnm.pgm", pgm);
  const std::string misnamed = ErrorOf([&] { ReadImage(tmp / "pnm.png"); });
  EXPECT_NE(misnamed.find("pnm.png: is not a PNG file"), std::string::npos) << misnamed;
  const std::string foreign = ErrorOf([&] { ReadImageInfo(tmp / "pnm.pgm"); });
  EXPECT_NE(foreign.find("pnm.pgm: is not an image ulr reads"), std::string::npos) << foreign;
}

// The photo extensions every photo- and mask-finding command shares are the reader's
// (EXR aside), each one written and read back, in either case.
TEST(Image, EveryPhotoExtensionIsOneTheReaderReads) {
  testkit::TempDir tmp;
  const std::vector<std::string>& extensions = PhotoExtensions();
  ASSERT_EQ(extensions.size(), 6u);
  EXPECT_EQ(extensions.front(), ".png");
  for (const std::string& e : extensions) {
    const fs::path file = tmp / ("photo" + e);
    WriteImage(file, Gradient(8, 6, 3));
    EXPECT_EQ(ReadImageInfo(file).width, 8) << e;
    EXPECT_TRUE(HasPhotoExtension(file)) << e;
  }
  EXPECT_TRUE(HasPhotoExtension("IMG_1.JPG"));
  EXPECT_TRUE(HasPhotoExtension("dir.d/IMG_1.TiFf"));
  EXPECT_FALSE(HasPhotoExtension("depth.exr"));
  EXPECT_FALSE(HasPhotoExtension("notes.txt"));
  EXPECT_FALSE(HasPhotoExtension("png"));
  const std::vector<fs::path> names = WithEachPhotoExtension("masks/IMG_1");
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names[0], fs::path("masks/IMG_1.png"));
  EXPECT_EQ(names[1], fs::path("masks/IMG_1.PNG"));
  EXPECT_EQ(names[3], fs::path("masks/IMG_1.JPG"));
  EXPECT_EQ(names.back(), fs::path("masks/IMG_1.BMP"));
}

// The OpenEXR header is walked before OpenEXR reads it: an attribute that declares more
// bytes than the file has, a data window past the pixel limit, a header cut short.
TEST(Image, AnExrHeaderIsCheckedBeforeOpenExrAllocatesWhatItDeclares) {
  testkit::TempDir tmp;
  WriteImage(tmp / "good.exr", Gradient(16, 9, 4), PixelDepth::kFloat32);
  const std::string good = testkit::ReadText(tmp / "good.exr");
  const auto patched = [&](const std::string& attribute, size_t offset, const std::string& bytes) {
    std::string file = good;
    const size_t at = file.find(attribute);
    EXPECT_NE(at, std::string::npos) << attribute;
    file.replace(at + attribute.size() + offset, bytes.size(), bytes);
    return file;
  };
  const auto le32 = [](uint32_t v) {
    return std::string{static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16), static_cast<char>(v >> 24)};
  };
  testkit::WriteText(tmp / "huge_attribute.exr", patched(std::string("compression\0compression\0", 24), 0, le32(0x7fffffff)));
  const std::string huge = ErrorOf([&] { ReadImage(tmp / "huge_attribute.exr"); });
  EXPECT_NE(huge.find("huge_attribute.exr: compression: OpenEXR attribute of type compression declares 2147483647 bytes"),
            std::string::npos) << huge;

  // A channel list declared 0 bytes long: OpenEXR reads it to its end regardless, and
  // would then read the rest of the header out of step (found by fuzzing: gigabytes).
  testkit::WriteText(tmp / "out_of_step.exr", patched(std::string("channels\0chlist\0", 16), 0, le32(0)));
  const std::string out_of_step = ErrorOf([&] { ReadImage(tmp / "out_of_step.exr"); });
  EXPECT_NE(out_of_step.find("out_of_step.exr: channels: OpenEXR attribute of type chlist: the channel list does not end"),
            std::string::npos) << out_of_step;

  // A preview declaring 2^32-1 x 2^32-1 pixels in 8 bytes (OpenEXR would allocate them).
  std::string preview = good;
  preview.insert(8, std::string("preview\0preview\0", 16) + le32(8) + le32(0xffffffffu) + le32(0xffffffffu));
  testkit::WriteText(tmp / "preview.exr", preview);
  const std::string huge_preview = ErrorOf([&] { ReadImageInfo(tmp / "preview.exr"); });
  EXPECT_NE(huge_preview.find("preview.exr: preview: OpenEXR attribute of type preview: the preview's size does not match"),
            std::string::npos) << huge_preview;

  SetImagePixelLimit(100'000'000);
  // dataWindow is box2i: xMin yMin xMax yMax after its 4-byte size; (0,0)-(19999,19999).
  testkit::WriteText(tmp / "bomb.exr", patched(std::string("dataWindow\0box2i\0", 17), 4 + 8, le32(19999) + le32(19999)));
  const std::string bomb = ErrorOf([&] { ReadImageInfo(tmp / "bomb.exr"); });
  EXPECT_NE(bomb.find("bomb.exr: declares 20000x20000 pixels"), std::string::npos) << bomb;
  SetImagePixelLimit(0);

  testkit::WriteText(tmp / "cut.exr", good.substr(0, 12));  // inside the first attribute's name
  const std::string cut = ErrorOf([&] { ReadImageInfo(tmp / "cut.exr"); });
  EXPECT_NE(cut.find("cut.exr: OpenEXR header ends inside"), std::string::npos) << cut;
  EXPECT_EQ(ReadImage(tmp / "good.exr").width, 16);  // the walk accepts what OpenEXR writes
}

// libpng allocates a chunk at its declared length and inflates compressed text in
// full: the chunk list is walked first (a 300-byte file asking for 2 GB of tEXt was
// found by fuzzing).
TEST(Image, APngChunkIsCheckedBeforeLibpngAllocatesWhatItDeclares) {
  testkit::TempDir tmp;
  testkit::WritePngHeaderOnly(tmp / "long_text.png", 8, 8, {{"tEXt", "Comment\0hello", 1936261210}});
  const std::string long_text = ErrorOf([&] { ReadImageInfo(tmp / "long_text.png"); });
  EXPECT_NE(long_text.find("long_text.png: PNG chunk 1 (tEXt) declares 1936261210 bytes, but"), std::string::npos)
      << long_text;

  // 64 MiB of zeros deflate to about 64 KiB: a caption no camera writes.
  std::string zeros(64u << 20, '\0');
  std::string deflated(compressBound(zeros.size()), '\0');
  uLongf deflated_size = deflated.size();
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(deflated.data()), &deflated_size, reinterpret_cast<const Bytef*>(zeros.data()),
                     zeros.size()), Z_OK);
  deflated.resize(deflated_size);
  testkit::WritePngHeaderOnly(tmp / "text_bomb.png", 8, 8, {{"zTXt", std::string("Comment\0\0", 9) + deflated}});
  const std::string bomb = ErrorOf([&] { ReadImage(tmp / "text_bomb.png"); });
  EXPECT_NE(bomb.find("text_bomb.png: PNG chunk 1 (zTXt) inflates to more than 16 MiB"), std::string::npos) << bomb;

  // A genuine caption passes, compressed or not.
  testkit::WritePngHeaderOnly(tmp / "captioned.png", 8, 8, {{"tEXt", std::string("Comment\0a vase", 15)}});
  EXPECT_EQ(ReadImageInfo(tmp / "captioned.png").width, 8);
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

// OpenImageIO's reorient (what a viewer or an "auto-rotate" export does with the EXIF
// orientation) undone: the stored pixels back, exactly. Codes 5 and 7 (mirrored; no
// camera writes them) by their definition instead (TIFF 6.0: 5 LeftTop, the stored 0th
// row is the visual left side and the 0th column the visual top: a transpose; 7
// RightBottom: the transverse), which is what jpegtran and ImageMagick do; OpenImageIO
// 2.4's reorient gives each the other.
TEST(Image, StoredFromDisplayedUndoesWhatAViewerDidForEveryOrientation) {
  Image stored(5, 3, 2);
  for (size_t i = 0; i < stored.data.size(); ++i) stored.data[i] = static_cast<float>(i);
  for (int orientation = 1; orientation <= 8; ++orientation) {
    Image displayed;
    if (orientation == 5 || orientation == 7) {
      displayed = Image(stored.height, stored.width, stored.channels);
      for (int y = 0; y < stored.height; ++y) {
        for (int x = 0; x < stored.width; ++x) {
          const int u = orientation == 5 ? y : stored.height - 1 - y;
          const int v = orientation == 5 ? x : stored.width - 1 - x;
          for (int c = 0; c < stored.channels; ++c) displayed.at(u, v, c) = stored.at(x, y, c);
        }
      }
    } else {
      OIIO::ImageSpec spec(stored.width, stored.height, stored.channels, OIIO::TypeDesc::FLOAT);
      spec.attribute("Orientation", orientation);
      OIIO::ImageBuf buffer(spec);
      buffer.set_pixels(OIIO::ROI(0, stored.width, 0, stored.height, 0, 1, 0, stored.channels), OIIO::TypeDesc::FLOAT,
                        stored.data.data());
      const OIIO::ImageBuf shown = OIIO::ImageBufAlgo::reorient(buffer);
      const OIIO::ROI roi = shown.roi();
      displayed = Image(roi.width(), roi.height(), stored.channels);
      shown.get_pixels(OIIO::ROI(roi.xbegin, roi.xend, roi.ybegin, roi.yend, 0, 1, 0, stored.channels),
                       OIIO::TypeDesc::FLOAT, displayed.data.data());
    }
    EXPECT_EQ(displayed.width, orientation >= 5 ? 3 : 5) << orientation;
    const Image back = StoredFromDisplayed(displayed, orientation);
    EXPECT_EQ(back.width, stored.width) << orientation;
    EXPECT_EQ(back.data, stored.data) << orientation;
  }
  EXPECT_THROW(StoredFromDisplayed(stored, 0), Error);
  EXPECT_THROW(StoredFromDisplayed(stored, 9), Error);
}

// Shrinking is OpenImageIO's own resize made separable: the same Lanczos-3 over six output
// pixels and the same edges, so every size and aspect matches it to float rounding, and a
// flat image stays flat to the last bit a float keeps.
TEST(Image, ShrinkingMatchesOpenImageIOsResize) {
  for (const auto& [w, h, out_w, out_h, channels] :
       std::vector<std::array<int, 5>>{{64, 48, 32, 24, 4}, {101, 77, 37, 29, 3}, {40, 30, 40, 7, 1}, {9, 5, 1, 1, 2}}) {
    Image image(w, h, channels);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < channels; ++c) {
          image.at(x, y, c) = static_cast<float>(0.5 + 0.4 * std::sin(0.37 * x * (c + 1)) * std::cos(0.23 * y) + ((x * 7 + y * 13) % 5) * 0.01);
        }
      }
    }
    const OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::FLOAT);
    const OIIO::ImageBuf source(spec, image.data.data());
    const OIIO::ImageBuf theirs =
        OIIO::ImageBufAlgo::resize(source, "", 0.0f, OIIO::ROI(0, out_w, 0, out_h, 0, 1, 0, channels));
    std::vector<float> expected(static_cast<size_t>(out_w) * out_h * channels);
    theirs.get_pixels(OIIO::ROI(0, out_w, 0, out_h, 0, 1, 0, channels), OIIO::TypeDesc::FLOAT, expected.data());
    const Image ours = ResizeImage(image, out_w, out_h);
    ASSERT_EQ(ours.data.size(), expected.size());
    double worst = 0.0;
    for (size_t i = 0; i < expected.size(); ++i) worst = std::max(worst, std::abs(double(ours.data[i]) - expected[i]));
    EXPECT_LT(worst, 2e-5) << w << "x" << h << " -> " << out_w << "x" << out_h;
  }
  const Image flat(50, 40, 3, 0.25f);
  for (const float v : ResizeImage(flat, 17, 9).data) EXPECT_NEAR(v, 0.25f, 1e-6f);
}

}  // namespace
}  // namespace ulr
