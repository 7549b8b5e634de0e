// Masks as datasets ship them: every naming convention FindMask knows, in its order,
// and JPEG masks read at a 50% threshold.
#include "io/image/mask.h"

#include <gtest/gtest.h>

#include <fstream>

#include "io/core/error.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// A disc of object (1) on background (0).
Image Disc(int width, int height, double radius) {
  Image mask(width, height, 1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double dx = x + 0.5 - 0.5 * width, dy = y + 0.5 - 0.5 * height;
      mask.at(x, y, 0) = dx * dx + dy * dy < radius * radius ? 1.0f : 0.0f;
    }
  }
  return mask;
}

TEST(Mask, FindsEachNamingConventionAndSaysWhich) {
  testkit::TempDir tmp;
  const Image disc = Disc(40, 30, 10);
  struct Case {
    std::string file;
    MaskNaming naming;
  };
  const Case cases[] = {{"A.JPG.png", MaskNaming::kColmap},   {"B.JPG", MaskNaming::kSameName},
                        {"C.png", MaskNaming::kStem},          {"D.jpg", MaskNaming::kStem},
                        {"E.PNG", MaskNaming::kStem},          {"F_mask.png", MaskNaming::kMaskSuffix},
                        {"G_mask.JPEG", MaskNaming::kMaskSuffix}};
  for (const Case& c : cases) WriteImage(tmp / c.file, disc);
  const std::string photos[] = {"A.JPG", "B.JPG", "C.JPG", "D.JPG", "E.JPG", "F.JPG", "G.JPG"};
  for (size_t i = 0; i < std::size(cases); ++i) {
    const std::optional<FoundMask> found = FindMask(tmp.path(), photos[i]);
    ASSERT_TRUE(found) << photos[i];
    EXPECT_EQ(found->file.filename().string(), cases[i].file);
    EXPECT_EQ(found->naming, cases[i].naming) << photos[i];
  }
  EXPECT_FALSE(FindMask(tmp.path(), "H.JPG"));
  try {
    RequireMask(tmp.path(), "H.JPG");
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(tmp.path().string()), std::string::npos) << what;
    EXPECT_NE(what.find("H.JPG.png"), std::string::npos) << what;
    EXPECT_NE(what.find("H_mask"), std::string::npos) << what;
  }
  EXPECT_NE(DescribeMaskNaming(MaskNaming::kColmap).find("COLMAP"), std::string::npos);
}

TEST(Mask, TriesTheConventionsInOrder) {
  testkit::TempDir tmp;
  const Image disc = Disc(40, 30, 10);
  for (const char* file : {"P.JPG.png", "P.JPG", "P.png", "P_mask.png"}) WriteImage(tmp / file, disc);
  EXPECT_EQ(FindMask(tmp.path(), "P.JPG")->naming, MaskNaming::kColmap);
  fs::remove(tmp / "P.JPG.png");
  EXPECT_EQ(FindMask(tmp.path(), "P.JPG")->naming, MaskNaming::kSameName);
  fs::remove(tmp / "P.JPG");
  EXPECT_EQ(FindMask(tmp.path(), "P.JPG")->naming, MaskNaming::kStem);
  fs::remove(tmp / "P.png");
  EXPECT_EQ(FindMask(tmp.path(), "P.JPG")->naming, MaskNaming::kMaskSuffix);
  // COLMAP names photos in sub-folders with their path; the masks follow it.
  fs::create_directories(tmp / "ring2");
  WriteImage(tmp / "ring2/Q_mask.png", disc);
  ASSERT_TRUE(FindMask(tmp.path(), "ring2/Q.JPG"));
  EXPECT_EQ(FindMask(tmp.path(), "ring2/Q.JPG")->file, tmp / "ring2/Q_mask.png");
}

TEST(Mask, NeverThePhotoItselfWhenMasksLieBesideThePhotos) {
  testkit::TempDir tmp;
  WriteImage(tmp / "IMG_1.png", Disc(40, 30, 12));  // the photo
  EXPECT_FALSE(FindMask(tmp.path(), "IMG_1.png", tmp / "IMG_1.png"));
  WriteImage(tmp / "IMG_1_mask.png", Disc(40, 30, 10));
  const std::optional<FoundMask> found = FindMask(tmp.path(), "IMG_1.png", tmp / "IMG_1.png");
  ASSERT_TRUE(found);
  EXPECT_EQ(found->file, tmp / "IMG_1_mask.png");
}

// A JPEG mask of 0 and 255 comes back with ringing around both (the datasets' masks do);
// read at 50% it is the mask that was drawn, up to a pixel along the edge.
TEST(Mask, JpegMasksAreThresholdedAtHalf) {
  testkit::TempDir tmp;
  const Image disc = Disc(120, 90, 30);
  WriteImage(tmp / "m.jpg", disc);
  const Image raw = ReadImage(tmp / "m.jpg");
  int noisy = 0;
  for (float v : raw.data) noisy += v != 0.0f && v != 1.0f;
  ASSERT_GT(noisy, 0) << "this JPEG came back exact: the test shows nothing";
  const Image mask = ReadMask(tmp / "m.jpg");
  ASSERT_EQ(mask.channels, 1);
  int differ = 0;
  for (size_t i = 0; i < mask.data.size(); ++i) {
    EXPECT_TRUE(mask.data[i] == 0.0f || mask.data[i] == 1.0f);
    differ += mask.data[i] != disc.data[i];
  }
  EXPECT_LE(differ, 2 * 3.1416 * 30 * 0.1) << "more than a tenth of the outline moved";
  EXPECT_NEAR(ObjectFraction(mask), ObjectFraction(disc), 0.002);
  // Colour masks (RGB, white object) read by their first channel.
  Image rgb(20, 10, 3, 0.0f);
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = 0.9f;
  EXPECT_DOUBLE_EQ(ObjectFraction(ReadMask((WriteImage(tmp / "rgb.png", rgb), tmp / "rgb.png"))), 0.5);
  std::ofstream(tmp / "broken.png") << "not a png";
  EXPECT_THROW(ReadMask(tmp / "broken.png"), Error);
}

TEST(Mask, AnInvertedMaskIsMostlyObjectAtItsBorder) {
  Image disc = Disc(64, 48, 16);
  EXPECT_DOUBLE_EQ(BorderObjectFraction(disc), 0.0);
  for (float& v : disc.data) v = 1.0f - v;  // white background, black object
  EXPECT_DOUBLE_EQ(BorderObjectFraction(disc), 1.0);
  // An object cut by the frame's bottom edge (a vase on a stand) is still the right way up.
  Image tall(64, 48, 1, 0.0f);
  for (int y = 10; y < 48; ++y)
    for (int x = 20; x < 44; ++x) tall.at(x, y, 0) = 1.0f;
  EXPECT_LT(BorderObjectFraction(tall), 0.5);
  EXPECT_DOUBLE_EQ(BorderObjectFraction(Image()), 0.0);
  EXPECT_DOUBLE_EQ(BorderObjectFraction(Image(1, 1, 1, 1.0f)), 1.0);
}

}  // namespace
}  // namespace ulr
