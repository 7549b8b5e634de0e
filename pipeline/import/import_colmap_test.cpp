#include "pipeline/import/import_colmap.h"

#include <gtest/gtest.h>

#include <iostream>

#include "io/bundle/bundle.h"
#include "io/core/error.h"
#include "io/image/image.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/progress.h"
#include "pipeline/synth/synth.h"
#include "tests/bundle_checks.h"
#include "tests/lens_scene.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::TempDir;

class ImportColmapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new fs::path(testkit::LensScene()); }
  static void TearDownTestSuite() { delete scene_; }
  static const fs::path& Scene() { return *scene_; }

  ImportColmapOptions Options(const fs::path& out) const {
    ImportColmapOptions o;
    o.sparse = Scene() / "colmap_gt";
    o.images = Scene() / "photos";
    o.mesh = Scene() / "mesh_gt.ply";
    o.masks = Scene() / "photo_masks";
    o.output = out;
    return o;
  }
  static fs::path* scene_;
};
fs::path* ImportColmapTest::scene_ = nullptr;

TEST_F(ImportColmapTest, UndistortsToTheGroundTruthBundle) {
  TempDir out;
  RunImportColmap(Options(out / "bundle"));
  const Bundle imported = ReadBundle(out / "bundle");
  const Bundle truth = ReadBundle(Scene() / "bundle");
  // Same cameras in the world, though the bundle is re-centred on the mesh.
  testkit::ExpectSameCameras(imported, truth, 1e-9, 1e-12);
  ASSERT_EQ(imported.views.size(), truth.views.size());
  double worst_psnr = 1e9;
  for (size_t i = 0; i < truth.views.size(); ++i) {
    const BundleView& a = imported.views[i];
    const BundleView& b = truth.views[i];
    // The undistorted photo against the same shot rendered through an ideal pinhole.
    const Image mask = ReadImage(Scene() / "bundle" / b.mask);
    const double psnr =
        ScoreImage(ReadImage(Scene() / "bundle" / b.image), ReadImage(out / "bundle" / a.image), mask).psnr_db;
    worst_psnr = std::min(worst_psnr, psnr);
  }
  std::cout << "undistorted photos vs ideal pinhole renders: worst PSNR " << worst_psnr << " dB\n";
  EXPECT_GE(worst_psnr, 36.0);

  // The imported bundle renders the held-out test views as well as the ground truth.
  testkit::ExpectHeldOutViewsLikeTheTruth(out / "bundle", Scene(), 0.5);
}

TEST_F(ImportColmapTest, HoldsOutEveryNthPhoto) {
  TempDir out;
  ImportColmapOptions o = Options(out / "bundle");
  o.holdout_every = 4;
  const ImportSummary s = RunImportColmap(o);
  EXPECT_EQ(s.views, 9);
  EXPECT_EQ(s.heldout, 3);
  EXPECT_EQ(ReadBundle(out / "bundle").heldout_views[0].name, "photo_003");
}

TEST_F(ImportColmapTest, BadInputIsAClearErrorAndWritesNothing) {
  TempDir out;
  const auto expect_error = [&](const ImportColmapOptions& o, const std::string& words) {
    try {
      RunImportColmap(o);
      FAIL() << "no error; expected '" << words << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.output));
  };
  ImportColmapOptions o = Options(out / "bundle");
  o.mesh.clear();
  expect_error(o, "--mesh is required");
  // A missing photo and a photo of the wrong size, in a copy of the photo folder.
  fs::copy(Scene() / "photos", out / "photos");
  fs::remove(out / "photos/photo_005.png");
  o = Options(out / "bundle");
  o.images = out / "photos";
  expect_error(o, "photo_005.png: photo is missing");
  WriteImage(out / "photos/photo_005.png", Image(10, 10, 3));
  expect_error(o, "photo_005.png: is 10x10 but its camera is 256x192");
  fs::create_directories(out / "masks");
  o = Options(out / "bundle");
  o.masks = out / "masks";
  expect_error(o, "no mask for photo_000.png");
}

}  // namespace
}  // namespace ulr
