// The photo folder checks that run before COLMAP: every bad input gets a clear answer.
#include "pipeline/reconstruct/photo_survey.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <fstream>

#include "io/core/error.h"
#include "io/image/image.h"
#include "pipeline/progress.h"
#include "tests/noise_image.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

using testkit::NoiseImage;

// A JPEG with the EXIF tags a camera writes.
void WriteJpegWithExif(const fs::path& path, const Image& image, int orientation, float focal_mm,
                       float focal_plane_x_resolution_per_mm, const std::string& taken = "") {
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  spec.attribute("Make", "TestMaker");
  spec.attribute("Model", "T-1");
  spec.attribute("Orientation", orientation);
  spec.attribute("Exif:FocalLength", focal_mm);
  spec.attribute("Exif:FocalPlaneXResolution", focal_plane_x_resolution_per_mm);
  spec.attribute("Exif:FocalPlaneResolutionUnit", 4);  // millimetres
  if (!taken.empty()) spec.attribute("Exif:DateTimeOriginal", taken);
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out && out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, image.data.data()));
  out->close();
}

std::string ErrorOf(const fs::path& folder, bool skip = false) {
  try {
    SurveyPhotos(folder, skip);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class PhotoSurveyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Progress::SetQuiet(true);
    fs::create_directories(photos);
  }
  testkit::TempDir tmp;
  fs::path photos = tmp / "photos";
};

TEST_F(PhotoSurveyTest, EmptyFolderNamesTheFolder) {
  const std::string e = ErrorOf(photos);
  EXPECT_NE(e.find(photos.string()), std::string::npos) << e;
  EXPECT_NE(e.find("no photos"), std::string::npos) << e;
}

TEST_F(PhotoSurveyTest, NonImagesAreIgnoredOrRefusedByName) {
  std::ofstream(photos / "notes.txt") << "a text file";
  EXPECT_NE(ErrorOf(photos).find("1 other files"), std::string::npos);
  std::ofstream(photos / "fake.jpg") << "not a jpeg at all";
  WriteImage(photos / "real.png", NoiseImage(32, 24, 1));
  const std::string e = ErrorOf(photos);
  EXPECT_NE(e.find("fake.jpg"), std::string::npos) << e;
  EXPECT_NE(e.find("--skip-bad-photos"), std::string::npos) << e;
}

TEST_F(PhotoSurveyTest, TruncatedJpegIsAnErrorUnlessSkipped) {
  WriteImage(photos / "a.jpg", NoiseImage(64, 48, 1));
  WriteImage(photos / "b.jpg", NoiseImage(64, 48, 2));
  const fs::path truncated = photos / "b.jpg";
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  const std::string e = ErrorOf(photos);
  EXPECT_NE(e.find("b.jpg"), std::string::npos) << e;
  EXPECT_EQ(e.find("a.jpg"), std::string::npos) << e;
  const PhotoSurvey s = SurveyPhotos(photos, true);
  EXPECT_EQ(s.photos, std::vector<std::string>{"a.jpg"});
  ASSERT_EQ(s.unreadable.size(), 1u);
  EXPECT_NE(s.unreadable[0].find("b.jpg"), std::string::npos);
}

TEST_F(PhotoSurveyTest, ByteIdenticalCopiesAreLeftOut) {
  WriteImage(photos / "a.png", NoiseImage(32, 24, 1));
  fs::copy_file(photos / "a.png", photos / "a_copy.png");
  WriteImage(photos / "b.png", NoiseImage(32, 24, 2));
  const PhotoSurvey s = SurveyPhotos(photos, false);
  EXPECT_EQ(s.photos, (std::vector<std::string>{"a.png", "b.png"}));
  ASSERT_EQ(s.duplicates.size(), 1u);
  EXPECT_EQ(s.duplicates[0].first, "a_copy.png");
  EXPECT_EQ(s.duplicates[0].second, "a.png");
  EXPECT_NE(SurveyWarnings(s).front().find("a_copy.png"), std::string::npos);
}

TEST_F(PhotoSurveyTest, MixedResolutionsGetOneCameraEach) {
  WriteImage(photos / "a.png", NoiseImage(64, 48, 1));
  WriteImage(photos / "b.png", NoiseImage(64, 48, 2));
  WriteImage(photos / "c.png", NoiseImage(48, 64, 3));  // portrait: its own intrinsics
  const PhotoSurvey s = SurveyPhotos(photos, false);
  ASSERT_EQ(s.groups.size(), 2u);
  size_t total = 0;
  for (const CameraGroup& g : s.groups) {
    total += g.photos.size();
    for (const std::string& p : g.photos) EXPECT_EQ(ReadImageInfo(photos / p).width, g.width);
  }
  EXPECT_EQ(total, 3u);
}

TEST_F(PhotoSurveyTest, ExifFocalLengthAndRotationAreRead) {
  // 35 mm at 100 px/mm on the focal plane: 3500 px.
  WriteJpegWithExif(photos / "a.jpg", NoiseImage(64, 48, 1), 1, 35.0f, 100.0f);
  WriteJpegWithExif(photos / "b.jpg", NoiseImage(64, 48, 2), 6, 35.0f, 100.0f);
  const PhotoMetadata m = ReadPhotoMetadata(photos / "b.jpg");
  EXPECT_EQ(m.make, "TestMaker");
  EXPECT_EQ(m.orientation, 6);
  EXPECT_NEAR(m.focal_length_mm, 35.0, 1e-4);
  // 3500 px is over 20x the 64 px width: absurd for this file, so not used.
  EXPECT_EQ(m.focal_length_px, 0.0);
  WriteJpegWithExif(photos / "c.jpg", NoiseImage(64, 48, 3), 1, 35.0f, 2.0f);  // 70 px
  EXPECT_NEAR(ReadPhotoMetadata(photos / "c.jpg").focal_length_px, 70.0, 1e-3);

  const PhotoSurvey s = SurveyPhotos(photos, false);
  EXPECT_EQ(s.rotated, std::vector<std::string>{"b.jpg"});
  ASSERT_EQ(s.groups.size(), 1u);  // same body, focal length and size
  EXPECT_NE(s.groups[0].label.find("TestMaker T-1, 35 mm, 64x48"), std::string::npos) << s.groups[0].label;
}

// Order neighbours follow capture order: EXIF time where every photo has one (a
// photographer who renamed files, or two cards merged), else names read as numbers.
TEST_F(PhotoSurveyTest, CaptureOrderIsExifTimeElseNamesReadAsNumbers) {
  WriteJpegWithExif(photos / "IMG_10.jpg", NoiseImage(64, 48, 1), 1, 35.0f, 100.0f, "2026:05:01 10:00:02");
  WriteJpegWithExif(photos / "IMG_9.jpg", NoiseImage(64, 48, 2), 1, 35.0f, 100.0f, "2026:05:01 10:00:03");
  WriteJpegWithExif(photos / "IMG_100.jpg", NoiseImage(64, 48, 3), 1, 35.0f, 100.0f, "2026:05:01 10:00:01");
  PhotoSurvey survey = SurveyPhotos(photos, false);
  EXPECT_EQ(survey.capture_order, (std::vector<std::string>{"IMG_100.jpg", "IMG_10.jpg", "IMG_9.jpg"}));
  EXPECT_EQ(survey.capture_order_source, "EXIF capture time");
  // One photo without a time: the names decide.
  WriteImage(photos / "IMG_11.png", NoiseImage(64, 48, 4));
  survey = SurveyPhotos(photos, false);
  EXPECT_EQ(survey.capture_order,
            (std::vector<std::string>{"IMG_9.jpg", "IMG_10.jpg", "IMG_11.png", "IMG_100.jpg"}));
  EXPECT_EQ(survey.capture_order_source, "file names");
}

}  // namespace
}  // namespace ulr
