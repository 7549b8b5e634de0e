// `ulr reconstruct`'s up-front checks: every problem with the inputs found before
// COLMAP runs, all of them at once, each naming its file.
#include "pipeline/reconstruct/input_checks.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "io/core/error.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "pipeline/progress.h"
#include "tests/noise_image.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

using testkit::NoiseImage;

// A centred block of object on background; `inverted`: the other way round.
Image BlockMask(int width, int height, bool inverted = false) {
  Image mask(width, height, 1, inverted ? 1.0f : 0.0f);
  for (int y = height / 4; y < 3 * height / 4; ++y)
    for (int x = width / 4; x < 3 * width / 4; ++x) mask.at(x, y, 0) = inverted ? 0.0f : 1.0f;
  return mask;
}

// `count` photos IMG_i.jpg of 64x48 with masks in `masks_folder` named by `mask_name`.
void WritePhotosAndMasks(const fs::path& photos, const fs::path& masks, int count,
                         const std::function<std::string(int)>& mask_name) {
  fs::create_directories(photos);
  fs::create_directories(masks);
  for (int i = 0; i < count; ++i) {
    WriteImage(photos / ("IMG_" + std::to_string(i) + ".jpg"), NoiseImage(64, 48, static_cast<uint32_t>(i)));
    WriteImage(masks / mask_name(i), BlockMask(64, 48));
  }
}

std::string Problems(const ReconstructOptions& options) {
  try {
    CheckReconstructInputs(options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class InputChecks : public ::testing::Test {
 protected:
  void SetUp() override { Progress::SetQuiet(true); }
  // Photos in PHOTOS, masks in MASKS, the bundle beside them.
  ReconstructOptions Options(const std::string& photos, const std::string& masks = "") const {
    ReconstructOptions options;
    options.photos = tmp / photos;
    if (!masks.empty()) options.masks = tmp / masks;
    options.output = tmp / "bundle";
    return options;
  }
  testkit::TempDir tmp;
};

TEST_F(InputChecks, GoodInputsPassAndSayWhichMaskNamingWasFound) {
  WritePhotosAndMasks(tmp / "photos", tmp / "masks", 4, [](int i) { return "IMG_" + std::to_string(i) + ".jpg"; });
  ReconstructOptions options = Options("photos", "masks");
  const CheckedInputs checked = CheckReconstructInputs(options);
  EXPECT_EQ(checked.survey.photos.size(), 4u);
  EXPECT_NE(checked.masks.find("4 named the photo's own file name"), std::string::npos) << checked.masks;
  EXPECT_NE(checked.masks.find("50%"), std::string::npos) << checked.masks;
  EXPECT_TRUE(checked.warnings.empty());
  EXPECT_FALSE(fs::exists(tmp / "bundle")) << "a check writes nothing";
  EXPECT_FALSE(fs::exists(tmp / "bundle.workspace")) << "a check writes nothing";
}

TEST_F(InputChecks, MasksBesideThePhotosAreNotPhotos) {
  WritePhotosAndMasks(tmp / "photos", tmp / "photos", 4,
                      [](int i) { return "IMG_" + std::to_string(i) + "_mask.png"; });
  ReconstructOptions options = Options("photos", "photos");
  const CheckedInputs checked = CheckReconstructInputs(options);
  EXPECT_EQ(checked.survey.photos.size(), 4u);
  EXPECT_NE(checked.masks.find("_mask"), std::string::npos) << checked.masks;
}

TEST_F(InputChecks, AnInvertedMaskIsWarnedAbout) {
  WritePhotosAndMasks(tmp / "photos", tmp / "masks", 4, [](int i) { return "IMG_" + std::to_string(i) + ".png"; });
  WriteImage(tmp / "masks/IMG_2.png", BlockMask(64, 48, /*inverted=*/true));
  ReconstructOptions options = Options("photos", "masks");
  const CheckedInputs checked = CheckReconstructInputs(options);
  ASSERT_EQ(checked.warnings.size(), 1u);
  EXPECT_NE(checked.warnings[0].find("IMG_2.png"), std::string::npos) << checked.warnings[0];
  EXPECT_NE(checked.warnings[0].find("probably inverted"), std::string::npos) << checked.warnings[0];
}

// Masks that carve nothing: full white ones, and a set where most are empty or full.
TEST_F(InputChecks, MasksThatCoverNothingOrEverythingAreWarnedAbout) {
  WritePhotosAndMasks(tmp / "photos", tmp / "masks", 4, [](int i) { return "IMG_" + std::to_string(i) + ".png"; });
  WriteImage(tmp / "masks/IMG_1.png", Image(64, 48, 1, 1.0f));
  ReconstructOptions options = Options("photos", "masks");
  CheckedInputs checked = CheckReconstructInputs(options);
  ASSERT_EQ(checked.warnings.size(), 2u);  // a full mask is mostly white at its border too
  EXPECT_NE(checked.warnings[1].find("1 masks mark (almost) every pixel as object (IMG_1.png)"), std::string::npos)
      << checked.warnings[1];
  WriteImage(tmp / "masks/IMG_2.png", Image(64, 48, 1, 0.0f));
  WriteImage(tmp / "masks/IMG_3.png", Image(64, 48, 1, 0.0f));
  checked = CheckReconstructInputs(options);
  ASSERT_FALSE(checked.warnings.empty());
  EXPECT_NE(checked.warnings.back().find("3 of 4 masks cover nothing or everything"), std::string::npos)
      << checked.warnings.back();
}

// Everything wrong at once: each problem named with its file, in one error.
TEST_F(InputChecks, EveryProblemIsListedAtOnceWithItsFile) {
  WritePhotosAndMasks(tmp / "photos", tmp / "masks", 6, [](int i) { return "IMG_" + std::to_string(i) + ".jpg.png"; });
  std::ofstream(tmp / "photos/IMG_5.jpg", std::ios::trunc) << "truncated";    // a photo that does not decode
  fs::remove(tmp / "masks/IMG_1.jpg.png");                                    // a missing mask
  WriteImage(tmp / "masks/IMG_2.jpg.png", BlockMask(32, 24));                 // the wrong size
  std::ofstream(tmp / "masks/IMG_3.jpg.png", std::ios::trunc) << "garbage";   // does not decode
  ReconstructOptions options = Options("photos", "masks");
  options.mesh = tmp / "no-such-mesh.ply";
  options.workspace = tmp / "photos/ws";                                      // inside an input
  const std::string what = Problems(options);
  ASSERT_FALSE(what.empty());
  EXPECT_NE(what.find("6 problems"), std::string::npos) << what;
  EXPECT_NE(what.find("nothing was run"), std::string::npos) << what;
  EXPECT_NE(what.find((tmp / "photos/IMG_5.jpg").string()), std::string::npos) << what;
  EXPECT_NE(what.find("no mask for IMG_1.jpg"), std::string::npos) << what;
  EXPECT_NE(what.find((tmp / "masks/IMG_2.jpg.png").string() + ": mask is 32x24, its photo IMG_2.jpg 64x48"),
            std::string::npos) << what;
  EXPECT_NE(what.find((tmp / "masks/IMG_3.jpg.png").string()), std::string::npos) << what;
  EXPECT_NE(what.find("no-such-mesh.ply"), std::string::npos) << what;
  EXPECT_NE(what.find("the workspace is inside the photo folder"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(tmp / "photos/ws")) << "a check writes nothing";
}

TEST_F(InputChecks, OutputsAndInputsMustNotNest) {
  WritePhotosAndMasks(tmp / "shoot/photos", tmp / "shoot/masks", 3,
                      [](int i) { return "IMG_" + std::to_string(i) + ".png"; });
  ReconstructOptions options;
  options.photos = tmp / "shoot/photos";
  options.output = tmp / "shoot/photos/bundle";
  EXPECT_NE(Problems(options).find("the output is inside the photo folder"), std::string::npos) << Problems(options);
  // --force onto a folder that holds the inputs would replace them.
  options.output = tmp / "shoot";
  options.force = true;
  EXPECT_NE(Problems(options).find("the photo folder is inside the output"), std::string::npos) << Problems(options);
  options.force = false;
  options.output = tmp / "bundle";
  options.masks = tmp / "shoot/masks";
  options.workspace = tmp / "shoot/masks/../masks/ws";  // the same place, spelt otherwise
  EXPECT_NE(Problems(options).find("the workspace is inside the mask folder"), std::string::npos) << Problems(options);
  options.workspace.clear();
  EXPECT_EQ(Problems(options), "");
}

TEST_F(InputChecks, AMeshThatReadsButHasNoFacesIsAProblem) {
  WritePhotosAndMasks(tmp / "photos", tmp / "masks", 3, [](int i) { return "IMG_" + std::to_string(i) + ".png"; });
  TriangleMesh points;
  points.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  WritePly(tmp / "points.ply", points);
  ReconstructOptions options = Options("photos");
  options.mesh = tmp / "points.ply";
  EXPECT_NE(Problems(options).find("points.ply: --mesh has no faces"), std::string::npos) << Problems(options);
}

TEST_F(InputChecks, DiskNeedGrowsWithPhotosAndShrinksWithMaxSize) {
  PhotoSurvey survey;
  CameraGroup group;
  group.width = 6000;
  group.height = 4000;
  group.photos.assign(100, "x.jpg");
  survey.groups = {group};
  const DiskNeed full = EstimateDiskNeed(survey, 8192, 0);
  EXPECT_NEAR(static_cast<double>(full.bundle_bytes), 100 * 6000.0 * 4000 * 1.5, 1e3);  // 3.6 GB of PNG
  EXPECT_GT(full.workspace_bytes, 100u * 8192u * 152u);
  const DiskNeed smaller = EstimateDiskNeed(survey, 8192, 3000);
  EXPECT_NEAR(static_cast<double>(smaller.bundle_bytes), static_cast<double>(full.bundle_bytes) / 4.0, 1e3);
}

// A full disk is found before the work: a 2 MiB tmpfs cannot hold a bundle of these
// photos. Needs root (mount); skipped otherwise.
TEST_F(InputChecks, TooLittleFreeSpaceIsFoundUpFront) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  fs::create_directories(tmp / "small");
  if (std::system(("mount -t tmpfs -o size=2m tmpfs " + (tmp / "small").string() + " 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (no CAP_SYS_ADMIN)";
  }
  fs::create_directories(tmp / "photos");
  for (int i = 0; i < 3; ++i) WriteImage(tmp / ("photos/IMG_" + std::to_string(i) + ".png"), NoiseImage(1200, 900, 7));
  ReconstructOptions options;
  options.photos = tmp / "photos";
  options.output = tmp / "small/bundle";
  const std::string what = Problems(options);
  std::system(("umount " + (tmp / "small").string()).c_str());
  EXPECT_NE(what.find((tmp / "small").string() + ": "), std::string::npos) << what;
  EXPECT_NE(what.find("GiB free"), std::string::npos) << what;
}

}  // namespace
}  // namespace ulr
