// The lumigraph renderer on synthetic scenes with exact ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "io/bundle/bundle.h"
#include "io/core/error.h"
#include "io/image/image.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/progress.h"
#include "pipeline/show/render_command.h"
#include "pipeline/synth/synth.h"
#include "render/context/headless_context.h"
#include "render/lumigraph/lumigraph_renderer.h"
#include "tests/mask_interior.h"
#include "tests/shared_scene.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::TempDir;

class LumigraphTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Progress::SetQuiet(true);
    tmp_ = new TempDir();
    dense_ = new fs::path(testkit::DenseJugScene());
    // One ring of 12: a sparse light field.
    SynthOptions sparse = testkit::DenseJugOptions();
    sparse.preset = "sparse";
    sparse.width = 128;
    sparse_ = new fs::path(testkit::SharedScene("lumigraph-sparse", sparse));
  }
  static void TearDownTestSuite() {
    delete tmp_;
    delete dense_;
    delete sparse_;
  }
  static const fs::path& Dense() { return *dense_; }
  static const fs::path& Sparse() { return *sparse_; }
  static fs::path Scratch(const std::string& name) { return *tmp_ / name; }

  HeadlessContext context_;
  static TempDir* tmp_;  // scratch
  static fs::path* dense_;
  static fs::path* sparse_;
};
TempDir* LumigraphTest::tmp_ = nullptr;
fs::path* LumigraphTest::dense_ = nullptr;
fs::path* LumigraphTest::sparse_ = nullptr;

using testkit::Interior;

Image Mask(const fs::path& bundle_dir, const BundleView& v) {
  return Interior(ReadImage(bundle_dir / v.mask));
}

bool AllFinite(const Image& image) {
  for (float v : image.data) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// A copy of `source`'s files with a different view list (images are linked, not copied).
void WriteDerivedBundle(const fs::path& source, const fs::path& target, Bundle bundle) {
  fs::create_directories(target);
  for (const auto& entry : fs::recursive_directory_iterator(source)) {
    const fs::path relative = fs::relative(entry.path(), source);
    if (entry.is_directory()) {
      fs::create_directories(target / relative);
    } else if (relative != "bundle.json" && !fs::exists(target / relative)) {
      fs::create_hard_link(entry.path(), target / relative);
    }
  }
  WriteBundle(bundle, target);
}

TEST_F(LumigraphTest, SourceViewsReproduceTheirPhotos) {
  const fs::path dir = Dense() / "bundle";
  const Bundle bundle = ReadBundle(dir);
  LumigraphRenderer renderer(bundle, dir, {});
  double worst = 1e9;
  for (size_t i = 0; i < bundle.views.size(); i += 7) {
    const BundleView& v = bundle.views[i];
    const Image rendered = EncodeSrgb(renderer.Render(v.camera, v.cam_from_local, {}));
    const double psnr = ScoreImage(ReadImage(dir / v.image), rendered, Mask(dir, v)).psnr_db;
    worst = std::min(worst, psnr);
    EXPECT_GE(psnr, 45.0) << v.name;
  }
  std::cout << "source views: worst PSNR " << worst << " dB inside the mask (less its silhouette band)\n";
}

// A proxy replaced after loading draws what a renderer loaded with it draws, bit for bit
// (its depth maps made again), and a different proxy draws something else.
TEST_F(LumigraphTest, AReplacedProxyDrawsAsIfLoadedWithIt) {
  const fs::path dir = Dense() / "bundle";
  Bundle bundle = ReadBundle(dir);
  const TriangleMesh truth = bundle.mesh;
  TriangleMesh shrunk = truth;
  for (Eigen::Vector3d& v : shrunk.vertices) v *= 0.9;
  LumigraphRenderer replaced(bundle, dir, {});
  const BundleView& v = bundle.heldout_views.empty() ? bundle.views[3] : bundle.heldout_views.front();
  const Image with_truth = replaced.Render(v.camera, v.cam_from_local, {});
  replaced.ReplaceProxy(shrunk);
  const Image after = replaced.Render(v.camera, v.cam_from_local, {});
  bundle.mesh = shrunk;
  LumigraphRenderer loaded(bundle, dir, {});
  const Image direct = loaded.Render(v.camera, v.cam_from_local, {});
  EXPECT_EQ(after.data, direct.data);
  EXPECT_NE(after.data, with_truth.data);
  replaced.ReplaceProxy(truth);
  EXPECT_EQ(replaced.Render(v.camera, v.cam_from_local, {}).data, with_truth.data);
  EXPECT_THROW(replaced.ReplaceProxy(TriangleMesh{}), Error);
}

// Every view's appearance gain is applied where its layer is made, in linear light: the
// blend of gained photos is the gained blend (the blend is linear in the colours), up to
// the layers' 8 bits; and gain 1 draws what a bundle without gains draws, bit for bit.
TEST_F(LumigraphTest, AViewsGainIsAppliedInLinearLight) {
  const fs::path dir = Dense() / "bundle";
  Bundle bundle = ReadBundle(dir);
  const BundleView& at = bundle.heldout_views.empty() ? bundle.views[3] : bundle.heldout_views.front();
  const Image plain = LumigraphRenderer(bundle, dir, {}).Render(at.camera, at.cam_from_local, {});
  for (BundleView& v : bundle.views) v.gain = Eigen::Vector3d::Ones();
  EXPECT_EQ(LumigraphRenderer(bundle, dir, {}).Render(at.camera, at.cam_from_local, {}).data, plain.data);
  const Eigen::Vector3d gain(0.8, 1.0, 0.6);  // below 1: no source pixel clips in its layer
  for (BundleView& v : bundle.views) v.gain = gain;
  const Image gained = LumigraphRenderer(bundle, dir, {}).Render(at.camera, at.cam_from_local, {});
  Eigen::Vector3d before = Eigen::Vector3d::Zero(), after = Eigen::Vector3d::Zero();
  for (int y = 0; y < plain.height; ++y) {
    for (int x = 0; x < plain.width; ++x) {
      if (plain.at(x, y, 3) < 0.99f) continue;  // drawn
      for (int c = 0; c < 3; ++c) {
        before[c] += plain.at(x, y, c);
        after[c] += gained.at(x, y, c);
      }
    }
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c] / before[c], gain[c], 0.01 * gain[c]) << "channel " << c;
}

TEST_F(LumigraphTest, HeldOutViewsImprovedBeatsDiffuseAndOcclusionHelps) {
  EvalOptions options;
  options.bundle = Dense() / "bundle";
  options.reference = Dense() / "test";
  const EvalReport improved = RunEval(options);
  options.blend.mode = BlendMode::kDiffuse;
  const EvalReport diffuse = RunEval(options);
  options.blend.mode = BlendMode::kBuehler;
  const EvalReport buehler = RunEval(options);
  options.blend.mode = BlendMode::kImproved;
  options.blend.occlusion = false;
  const EvalReport no_occlusion = RunEval(options);
  std::cout << "held-out mean PSNR / SSIM: improved " << improved.mean_psnr_db << " / "
            << improved.mean_ssim << ", buehler " << buehler.mean_psnr_db << " / " << buehler.mean_ssim
            << ", diffuse " << diffuse.mean_psnr_db << " / " << diffuse.mean_ssim
            << ", improved without occlusion " << no_occlusion.mean_psnr_db << " / "
            << no_occlusion.mean_ssim << "\n";
  EXPECT_GE(improved.mean_psnr_db - diffuse.mean_psnr_db, 2.0);
  EXPECT_GT(improved.mean_ssim, diffuse.mean_ssim);
  // Where the handle hides part of the body from some source views, the depth test
  // removes their ghosts: the views that change most improve, none gets worse.
  double best_gain = -1e9, worst_gain = 1e9;
  for (size_t i = 0; i < improved.views.size(); ++i) {
    const double gain = improved.views[i].scores.psnr_db - no_occlusion.views[i].scores.psnr_db;
    best_gain = std::max(best_gain, gain);
    worst_gain = std::min(worst_gain, gain);
  }
  std::cout << "occlusion: per-view PSNR gain " << worst_gain << " .. " << best_gain << " dB\n";
  EXPECT_GT(improved.mean_psnr_db, no_occlusion.mean_psnr_db);
  EXPECT_GT(best_gain, 0.5);
  EXPECT_GT(worst_gain, -0.1);
}

// Honest timing: the GPU's own time for the drawing (a GL_TIME_ELAPSED query) and the
// readback apart; both lie within the wall clock round the two.
TEST_F(LumigraphTest, EvalTimesTheGpuApartFromTheReadback) {
  EvalOptions options;
  options.bundle = Dense() / "bundle";
  options.reference = Dense() / "test";
  const EvalReport report = RunEval(options);
  ASSERT_FALSE(report.views.empty());
  for (const ViewScore& v : report.views) {
    EXPECT_GT(v.gpu_ms, 0.0) << v.name;
    EXPECT_GT(v.readback_ms, 0.0) << v.name;
    // The query ends inside Draw() and its result is waited for before the readback starts.
    EXPECT_LE(v.gpu_ms + v.readback_ms, v.ms * 1.01 + 0.05) << v.name;
  }
  EXPECT_GT(report.gpu_ms_per_frame, 0.0);
  const std::string json = EvalReportJson(report);
  EXPECT_NE(json.find("\"gpu_ms_per_frame\""), std::string::npos);
  EXPECT_NE(json.find("\"readback_ms_per_frame\""), std::string::npos);
  std::cout << "per frame: " << report.ms_per_frame << " ms, GPU " << report.gpu_ms_per_frame << " ms, readback "
            << report.readback_ms_per_frame << " ms\n";
}

TEST_F(LumigraphTest, StableForEveryAlphaOnASparseScene) {
  const fs::path dir = Sparse() / "bundle";
  const Bundle bundle = ReadBundle(dir);
  LumigraphRenderer renderer(bundle, dir, {});
  BlendSettings settings;
  settings.fallback = Fallback::kTransparent;  // so "no colour" is visible as alpha 0
  Image coverage_at_alpha_1;
  for (double alpha : {1.0, 16.0, 100.0, 1000.0, 10000.0}) {
    settings.alpha = alpha;
    for (const BundleView& v : bundle.heldout_views) {
      const Image rgba = renderer.Render(v.camera, v.cam_from_local, settings);
      ASSERT_TRUE(AllFinite(rgba)) << "alpha " << alpha;
      // Which pixels get colour depends on validity (in image, unoccluded, c > 0), not
      // on alpha: weights never underflow to all-zero.
      Image coverage(rgba.width, rgba.height, 1);
      for (int y = 0; y < rgba.height; ++y) {
        for (int x = 0; x < rgba.width; ++x) coverage.at(x, y, 0) = rgba.at(x, y, 3);
      }
      if (alpha == 1.0 && &v == &bundle.heldout_views.front()) coverage_at_alpha_1 = coverage;
      if (&v == &bundle.heldout_views.front()) {
        EXPECT_EQ(coverage.data, coverage_at_alpha_1.data) << "alpha " << alpha;
      }
    }
  }
}

TEST_F(LumigraphTest, DuplicatedViewsChangeNothingUpTo300Views) {
  const fs::path dir = Sparse() / "bundle";
  const Bundle original = ReadBundle(dir);
  Bundle many = original;
  many.views.clear();
  for (int copy = 0; many.views.size() < 300; ++copy) {
    for (const BundleView& v : original.views) {
      if (many.views.size() == 300) break;
      BundleView duplicate = v;
      duplicate.name = v.name + "_" + std::to_string(copy);
      many.views.push_back(duplicate);
    }
  }
  WriteDerivedBundle(dir, Scratch("many"), many);
  const Bundle reread = ReadBundle(Scratch("many"));
  ASSERT_EQ(reread.views.size(), 300u);
  LumigraphRenderer a(original, dir, {});
  LumigraphRenderer b(reread, Scratch("many"), {});
  const BundleView& test = original.heldout_views[0];
  BlendSettings settings;
  settings.alpha = 16.0;  // the same alpha for both (auto alpha sees duplicates as dense)
  const Image ra = a.Render(test.camera, test.cam_from_local, settings);
  const Image rb = b.Render(test.camera, test.cam_from_local, settings);
  ASSERT_TRUE(AllFinite(rb));
  // Copies of a view add equal weights: the normalized blend is the same.
  const double psnr = ScoreImage(EncodeSrgb(ra), EncodeSrgb(rb), Image()).psnr_db;
  EXPECT_GE(psnr, 50.0);
}

TEST_F(LumigraphTest, OneAndTwoViews) {
  const fs::path dir = Sparse() / "bundle";
  const Bundle original = ReadBundle(dir);
  for (size_t count : {1u, 2u}) {
    Bundle few = original;
    few.views.resize(count);
    const fs::path target = Scratch("few" + std::to_string(count));
    WriteDerivedBundle(dir, target, few);
    LumigraphRenderer renderer(ReadBundle(target), target, {});
    // At its own view a single view is exact; elsewhere no NaN, and the fallback fills in.
    const BundleView& v = original.views[0];
    const Image own = EncodeSrgb(renderer.Render(v.camera, v.cam_from_local, {}));
    EXPECT_GE(ScoreImage(ReadImage(dir / v.image), own, Mask(dir, v)).psnr_db, 45.0) << count;
    for (const BundleView& t : original.heldout_views) {
      EXPECT_TRUE(AllFinite(renderer.Render(t.camera, t.cam_from_local, {}))) << count;
    }
    if (count == 1) {
      EXPECT_EQ(renderer.auto_alpha(), 16.0);  // no neighbour to measure: the paper's default
    } else {
      // Two views: c^alpha = 1/2 at the angle between them, seen from the scene centre.
      const Eigen::Vector3d a = (CameraCenter(original.views[0].cam_from_local) - original.scene.center).normalized();
      const Eigen::Vector3d b = (CameraCenter(original.views[1].cam_from_local) - original.scene.center).normalized();
      const double expected = std::clamp(std::log(0.5) / std::log(a.dot(b)), 1.0, 10000.0);
      EXPECT_NEAR(renderer.auto_alpha(), expected, 1e-6 * expected);
    }
  }
}

TEST_F(LumigraphTest, MixedSizesAndAspectsAreNotStretched) {
  const fs::path dir = Sparse() / "bundle";
  Bundle mixed = ReadBundle(dir);
  const fs::path target = Scratch("mixed");
  WriteDerivedBundle(dir, target, mixed);  // files first; views edited below
  // View 1 at half size; view 2 cropped to a tall, non-square window.
  {
    BundleView& v = mixed.views[1];
    const Image half = ResizeImage(ReadImage(dir / v.image), v.camera.width / 2, v.camera.height / 2);
    const Image half_mask = ResizeImage(ReadImage(dir / v.mask), v.camera.width / 2, v.camera.height / 2);
    v.image = "images/half.png";
    v.mask = "masks/half.png";
    WriteImage(target / v.image, half);
    WriteImage(target / v.mask, half_mask);
    const double s = 0.5;
    v.camera = {v.camera.width / 2, v.camera.height / 2, v.camera.fx * s, v.camera.fy * s,
                v.camera.cx * s, v.camera.cy * s};
  }
  const int x0 = 30, y0 = 4, w = 60, h = 88;
  {
    BundleView& v = mixed.views[2];
    const Image photo = ReadImage(dir / v.image);
    const Image mask = ReadImage(dir / v.mask);
    Image crop(w, h, photo.channels), crop_mask(w, h, 1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < photo.channels; ++c) crop.at(x, y, c) = photo.at(x0 + x, y0 + y, c);
        crop_mask.at(x, y, 0) = mask.at(x0 + x, y0 + y, 0);
      }
    }
    v.image = "images/crop.png";
    v.mask = "masks/crop.png";
    WriteImage(target / v.image, crop);
    WriteImage(target / v.mask, crop_mask);
    v.camera = {w, h, v.camera.fx, v.camera.fy, v.camera.cx - x0, v.camera.cy - y0};
  }
  WriteBundle(mixed, target);
  const Bundle reread = ReadBundle(target);
  LumigraphRenderer renderer(reread, target, {});
  // Rendering at the cropped view's camera reproduces the crop: the layer holds it at
  // its own aspect, and uv follows its own intrinsics.
  const BundleView& cropped = reread.views[2];
  const Image own = EncodeSrgb(renderer.Render(cropped.camera, cropped.cam_from_local, {}));
  EXPECT_GE(ScoreImage(ReadImage(target / cropped.image), own, Interior(ReadImage(target / cropped.mask))).psnr_db, 45.0);
  // The half-size view, seen at its own camera, is its own photo too.
  const BundleView& half = reread.views[1];
  const Image own_half = EncodeSrgb(renderer.Render(half.camera, half.cam_from_local, {}));
  EXPECT_GE(ScoreImage(ReadImage(target / half.image), own_half, Interior(ReadImage(target / half.mask))).psnr_db, 45.0);
}

TEST_F(LumigraphTest, AViewThatSeesNothingChangesNothing) {
  const fs::path dir = Sparse() / "bundle";
  const Bundle original = ReadBundle(dir);
  Bundle extra = original;
  BundleView away = original.views[0];
  away.name = "looking_away";
  // Turned around: the object is behind this camera, so it has no valid pixel.
  away.cam_from_local.rotation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                 away.cam_from_local.rotation;
  away.cam_from_local.translation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                    away.cam_from_local.translation;
  extra.views.push_back(away);
  WriteDerivedBundle(dir, Scratch("away"), extra);
  LumigraphRenderer a(original, dir, {});
  LumigraphRenderer b(ReadBundle(Scratch("away")), Scratch("away"), {});
  BlendSettings settings;
  settings.alpha = 16.0;
  const BundleView& t = original.heldout_views[1];
  const Image ra = a.Render(t.camera, t.cam_from_local, settings);
  const Image rb = b.Render(t.camera, t.cam_from_local, settings);
  ASSERT_TRUE(AllFinite(rb));
  EXPECT_EQ(ra.data, rb.data);
}

// View selection is checked against the full loop on views that are hard
// for it: the held-out views (the handle hides part of the body from some sources),
// a source view itself and a hair beside it (the epipole), and a close-up.
std::vector<BundleView> HardViews(const Bundle& bundle) {
  std::vector<BundleView> hard(bundle.heldout_views.begin(),
                               bundle.heldout_views.begin() + std::min<size_t>(3, bundle.heldout_views.size()));
  const BundleView& source = bundle.views[5];
  hard.push_back(source);
  BundleView beside = source;
  beside.cam_from_local.translation.x() += 1e-4 * bundle.scene.radius;
  hard.push_back(beside);
  BundleView close = bundle.heldout_views.at(0);
  const Eigen::Vector3d center = CameraCenter(close.cam_from_local);
  const Eigen::Vector3d nearer = bundle.scene.center + 0.6 * (center - bundle.scene.center);
  close.cam_from_local.translation = -(close.cam_from_local.rotation * nearer);
  hard.push_back(close);
  return hard;
}

// The same photos with every camera zoomed in twice about its centre: each then sees a
// part of the object, so image borders (and their fades) cross the surface everywhere.
// The pictures no longer fit the cameras, which does not matter to a comparison of
// two ways of blending them.
fs::path ZoomedBundle(const fs::path& source, const fs::path& target) {
  Bundle zoomed = ReadBundle(source);
  for (BundleView& v : zoomed.views) {
    v.camera.fx *= 2.0;
    v.camera.fy *= 2.0;
  }
  WriteDerivedBundle(source, target, zoomed);
  return target;
}

float LargestDifference(const Image& a, const Image& b) {
  float largest = 0.0f;
  for (size_t i = 0; i < a.data.size(); ++i) largest = std::max(largest, std::abs(a.data[i] - b.data[i]));
  return largest;
}

TEST_F(LumigraphTest, ExactViewSelectionIsTheFullLoopBitForBit) {
  const fs::path dir = Dense() / "bundle";
  for (const fs::path& bundle_dir : {dir}) {
    const Bundle bundle = ReadBundle(bundle_dir);
    LumigraphRenderer renderer(bundle, bundle_dir, {});
    for (const BlendMode mode : {BlendMode::kImproved, BlendMode::kBuehler}) {
      BlendSettings selected;
      selected.mode = mode;
      selected.max_dropped_weight = 0.0;
      BlendSettings full = selected;
      full.selection_tile = 0;
      double views_per_tile = 0.0;
      for (const BundleView& v : HardViews(bundle)) {
        const Image exact = renderer.Render(v.camera, v.cam_from_local, full);
        const Image rendered = renderer.Render(v.camera, v.cam_from_local, selected);
        views_per_tile += renderer.LastSelectionStats().mean_views;
        EXPECT_EQ(rendered.data, exact.data) << bundle_dir << " " << BlendModeName(mode) << " " << v.name;
      }
      views_per_tile /= static_cast<double>(HardViews(bundle).size());
      std::cout << bundle_dir.filename() << " " << BlendModeName(mode) << ": " << views_per_tile << " of "
                << bundle.views.size() << " views per tile, exact\n";
      // Not vacuous: even with no budget, the views that cannot see a tile (or see it
      // from beyond 90 degrees) leave its list.
      EXPECT_LT(views_per_tile, 0.75 * static_cast<double>(bundle.views.size())) << BlendModeName(mode);
    }
  }
}

// A dropped share s moves a colour by at most s: the bounded blend is within its budget
// of the exact blend on every pixel (where a pixel's own kept weight cannot bound the
// dropped share, it blends every view).
TEST_F(LumigraphTest, BoundedViewSelectionStaysWithinItsBudgetOnEveryPixel) {
  const fs::path dir = Dense() / "bundle";
  const fs::path zoomed = ZoomedBundle(dir, Scratch("zoomed-bounded"));
  for (const fs::path& bundle_dir : {dir, zoomed}) {
    const Bundle bundle = ReadBundle(bundle_dir);
    LumigraphRenderer renderer(bundle, bundle_dir, {});
    BlendSettings full;
    full.selection_tile = 0;
    for (const double budget : {0.01, 0.1}) {
      BlendSettings bounded;
      bounded.max_dropped_weight = budget;
      float worst = 0.0f;
      double views_per_tile = 0.0, changed = 0.0, pixels = 0.0;
      for (const BundleView& v : HardViews(bundle)) {
        const Image exact = renderer.Render(v.camera, v.cam_from_local, full);
        const Image rendered = renderer.Render(v.camera, v.cam_from_local, bounded);
        ASSERT_TRUE(AllFinite(rendered));
        views_per_tile += renderer.LastSelectionStats().mean_views;
        EXPECT_LE(renderer.LastSelectionStats().max_dropped_share, budget);
        const float difference = LargestDifference(rendered, exact);
        worst = std::max(worst, difference);
        // Float rounding of the two sums (a few ulp of a colour <= 1) on top of the budget.
        EXPECT_LE(difference, budget + 1e-5) << bundle_dir << " budget " << budget << " " << v.name;
        for (size_t i = 0; i < exact.data.size(); i += 4) {
          changed += exact.data[i] != rendered.data[i] ? 1.0 : 0.0;
          pixels += 1.0;
        }
      }
      views_per_tile /= static_cast<double>(HardViews(bundle).size());
      std::cout << bundle_dir.filename() << " budget " << budget << ": " << views_per_tile << " of "
                << bundle.views.size() << " views per tile, largest difference " << worst << ", "
                << 100.0 * changed / pixels << "% of pixels changed\n";
      EXPECT_LT(views_per_tile, 0.5 * static_cast<double>(bundle.views.size()));
      EXPECT_GT(changed, 0.0);  // the budget was used: this compares two different blends
    }
  }
}

// Colours are stored premultiplied by the mask: what lay behind the object in the
// photos (a backdrop, a wall) never reaches a pixel, even where the views are shrunk and
// filtered. Two copies of a capture that differ only there render the same, bit for bit.
TEST_F(LumigraphTest, TheBackgroundBehindTheMaskNeverBleedsIntoTheSilhouette) {
  const fs::path dir = Sparse() / "bundle";
  const Bundle bundle = ReadBundle(dir);
  std::vector<Image> renders;
  for (const float background : {0.0f, 1.0f}) {
    const fs::path target = Scratch(background == 0.0f ? "backdrop-black" : "backdrop-white");
    Bundle painted = bundle;
    fs::create_directories(target / "painted");
    for (BundleView& v : painted.views) {
      Image photo = ReadImage(dir / v.image);
      const Image mask = ReadImage(dir / v.mask);
      for (int y = 0; y < photo.height; ++y) {
        for (int x = 0; x < photo.width; ++x) {
          if (mask.at(x, y, 0) > 0.5f) continue;
          for (int c = 0; c < photo.channels; ++c) photo.at(x, y, c) = background;
        }
      }
      v.image = "painted/" + v.name + ".png";
      WriteImage(target / v.image, photo);
    }
    WriteDerivedBundle(dir, target, painted);
    LumigraphLoadOptions load;
    load.texture_size = 40;  // a third of the photos' size: resizing and mipmaps mix texels
    LumigraphRenderer renderer(ReadBundle(target), target, load);
    const BundleView& t = bundle.heldout_views[0];
    renders.push_back(renderer.Render(t.camera, t.cam_from_local, {}));
  }
  EXPECT_EQ(renders[0].data, renders[1].data);
}

}  // namespace
}  // namespace ulr
