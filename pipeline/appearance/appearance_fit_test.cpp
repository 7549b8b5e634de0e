#include "pipeline/appearance/appearance_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "pipeline/appearance/appearance.h"
#include "pipeline/eval/reference_views.h"
#include "pipeline/eval/scoring.h"
#include "pipeline/progress.h"
#include "pipeline/synth/synth.h"
#include "render/context/headless_context.h"
#include "render/lumigraph/lumigraph_renderer.h"
#include "tests/shared_scene.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {
namespace fs = std::filesystem;

// The matte stone (radiance the same from every view: any disagreement between photos
// is their gains), photographed with jittered exposures and white balances.
fs::path StoneScene(const std::string& name, double exposure_ev, double white_balance) {
  SynthOptions synth;
  synth.preset = "ci";
  synth.object = "stone";
  synth.test_views = 4;
  synth.exposure_jitter = exposure_ev;
  synth.white_balance_jitter = white_balance;
  return testkit::SharedScene("appearance-" + name, synth);
}

// The gain that undoes each photo's true exposure and white balance (scene.json), in the
// fit's gauge: per channel, a geometric mean of 1 over the views.
std::vector<Eigen::Vector3d> TrueCorrections(const fs::path& scene) {
  const nlohmann::json json = nlohmann::json::parse(testkit::ReadText(scene / "scene.json"));
  std::vector<Eigen::Vector3d> log_gains;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const nlohmann::json& p : json["photos"]) {
    Eigen::Vector3d log_gain = Eigen::Vector3d::Constant(-std::log(p["exposure"].get<double>()));
    if (p.contains("white_balance")) {
      for (int c = 0; c < 3; ++c) log_gain[c] -= std::log(p["white_balance"][c].get<double>());
    }
    log_gains.push_back(log_gain);
    mean += log_gain;
  }
  mean /= static_cast<double>(log_gains.size());
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& g : log_gains) out.push_back((g - mean).array().exp().matrix());
  return out;
}

double WorstRelativeError(const std::vector<Eigen::Vector3d>& fitted, const std::vector<Eigen::Vector3d>& truth) {
  double worst = 0.0;
  for (size_t v = 0; v < truth.size(); ++v) {
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(fitted[v][c] / truth[v][c] - 1.0));
  }
  return worst;
}

// The appearance-matched PSNR of the bundle's held-out views, rendered with its views'
// gains as they are in `bundle`.
double HeldOutMatchedPsnr(const Bundle& bundle, const fs::path& directory) {
  const std::vector<LoadedReference> references = LoadReferences(ReferenceViews(directory, "", bundle, nullptr));
  LumigraphRenderer renderer(bundle, directory, LumigraphLoadOptions{});
  double sum = 0.0;
  for (const LoadedReference& r : references) {
    sum += ScoreMatchedRender(r, renderer.Render(r.camera.camera, r.camera.cam_from_local, BlendSettings{})).psnr_db;
  }
  return sum / static_cast<double>(references.size());
}

// Photos taken at jittered exposures (0.3 EV) and white balances (5%): the fit finds each
// photo's correction within 1% (after the gauge), and the blend of the corrected photos
// renders the held-out views better than the blend of the photos as taken.
TEST(AppearanceFit, RecoversEachPhotosExposureAndWhiteBalance) {
  Progress::SetQuiet(true);
  const fs::path scene = StoneScene("stone-jitter", 0.3, 0.05);
  Bundle bundle = ReadBundle(scene / "bundle");
  HeadlessContext context;
  const std::vector<ViewPairRatio> pairs = MeasureViewPairs(bundle, scene / "bundle", AppearanceFitOptions{});
  const AppearanceFit fit = FitAppearance(pairs, bundle.views.size(), AppearanceModel::kWhiteBalance);
  const std::vector<Eigen::Vector3d> truth = TrueCorrections(scene);
  ASSERT_EQ(fit.gains.size(), bundle.views.size());
  ASSERT_EQ(truth.size(), bundle.views.size());
  EXPECT_EQ(fit.views, bundle.views.size()) << fit.Describe();
  EXPECT_LT(WorstRelativeError(fit.gains, truth), 0.01) << fit.Describe();
  EXPECT_LT(fit.rms_after, 0.1 * fit.rms_before) << fit.Describe();

  const double as_taken = HeldOutMatchedPsnr(bundle, scene / "bundle");
  Bundle corrected = bundle;
  for (size_t v = 0; v < corrected.views.size(); ++v) corrected.views[v].gain = fit.gains[v];
  const double with_gains = HeldOutMatchedPsnr(corrected, scene / "bundle");
  EXPECT_GT(with_gains, as_taken + 0.3) << "as taken " << as_taken << " dB, with the gains " << with_gains << " dB";
}

// One gain per photo: the exposure model fits what the channels share (R = G = B), the
// geometric mean of the three channels' corrections.
TEST(AppearanceFit, TheExposureModelGivesOneGainPerPhoto) {
  Progress::SetQuiet(true);
  const fs::path scene = StoneScene("stone-jitter", 0.3, 0.05);
  const Bundle bundle = ReadBundle(scene / "bundle");
  HeadlessContext context;
  const AppearanceFit fit = FitAppearance(MeasureViewPairs(bundle, scene / "bundle", AppearanceFitOptions{}),
                                          bundle.views.size(), AppearanceModel::kExposure);
  std::vector<Eigen::Vector3d> shared;
  for (const Eigen::Vector3d& g : TrueCorrections(scene)) {
    shared.push_back(Eigen::Vector3d::Constant(std::cbrt(g.x() * g.y() * g.z())));
  }
  for (const Eigen::Vector3d& g : fit.gains) {
    EXPECT_EQ(g.x(), g.y());
    EXPECT_EQ(g.y(), g.z());
  }
  EXPECT_LT(WorstRelativeError(fit.gains, shared), 0.01) << fit.Describe();
}

// Pairs of views whose surface differs anyway (a highlight in one of them, an occlusion
// the proxy misses) are outliers to the Cauchy loss: with a tenth of the pairs 10-40%
// brighter on one side, the gains stay within 2% of the truth.
TEST(AppearanceFit, ATenthOfThePairsBeingHighlightsMovesTheGainsLessThanTwoPercent) {
  constexpr int kViews = 40;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.2), noise(0.0, 0.002);
  std::uniform_real_distribution<double> highlight(0.1, 0.4);
  std::vector<Eigen::Vector3d> log_gain(kViews);
  for (Eigen::Vector3d& g : log_gain) g = Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
  std::vector<ViewPairRatio> pairs;
  for (uint32_t a = 0; a < kViews; ++a) {
    for (uint32_t step = 1; step <= 3; ++step) {
      ViewPairRatio p;
      p.a = a;
      p.b = (a + step) % kViews;
      p.pixels = 1000;
      for (int c = 0; c < 3; ++c) p.log_ratio[c] = log_gain[p.a][c] - log_gain[p.b][c] + noise(rng);
      if (pairs.size() % 10 == 3) p.log_ratio += Eigen::Vector3d::Constant(highlight(rng));
      pairs.push_back(p);
    }
  }
  const AppearanceFit fit = FitAppearance(pairs, kViews, AppearanceModel::kWhiteBalance);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& g : log_gain) mean += g / kViews;
  std::vector<Eigen::Vector3d> truth;
  for (const Eigen::Vector3d& g : log_gain) truth.push_back((mean - g).array().exp().matrix());
  EXPECT_LT(WorstRelativeError(fit.gains, truth), 0.02) << fit.Describe();
}

// A photo that no longer decodes (read on a worker thread) is an error naming it, not a
// crash.
TEST(AppearanceFit, AnUnreadablePhotoIsAnErrorNamingIt) {
  Progress::SetQuiet(true);
  const fs::path scene = StoneScene("stone-none", 0.0, 0.0);
  testkit::TempDir temp;
  const fs::path bundle_dir = temp / "bundle";
  fs::copy(scene / "bundle", bundle_dir, fs::copy_options::recursive);
  const Bundle bundle = ReadBundle(bundle_dir);
  const fs::path broken = bundle_dir / bundle.views[7].image;
  std::ofstream(broken, std::ios::binary | std::ios::trunc) << "not a PNG any more";
  HeadlessContext context;
  try {
    MeasureViewPairs(bundle, bundle_dir, AppearanceFitOptions{});
    ADD_FAILURE() << "read a broken photo";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bundle.views[7].image.filename().string()), std::string::npos) << e.what();
  }
}

TEST(AppearanceFit, TooFewPairsAreAnErrorAndBadOptionsAreRefused) {
  EXPECT_THROW(FitAppearance({}, 5, AppearanceModel::kExposure), Error);
  EXPECT_NO_THROW(FitAppearance({}, 5, AppearanceModel::kNone));
  AppearanceFitOptions options;
  options.max_pair_angle_deg = 0.0;
  EXPECT_THROW(options.Check(), Error);
  options = {};
  options.peak_half_width = std::nan("");
  EXPECT_THROW(options.Check(), Error);
  EXPECT_THROW(ParseAppearanceChoice("vignetting"), Error);
  EXPECT_EQ(ParseAppearanceChoice("white-balance"), AppearanceChoice::kWhiteBalance);
}

// `auto` on photos that agree chooses none and leaves bundle.json byte for byte; on
// photos of jittered exposure and white balance it chooses a model and rewrites
// bundle.json alone.
TEST(Appearance, AutoChoosesNoneWhereThePhotosAgreeAndAGainWhereTheyDoNot) {
  Progress::SetQuiet(true);
  for (const auto& [name, exposure, white_balance, chooses_none] :
       {std::tuple{"stone-none", 0.0, 0.0, true}, std::tuple{"stone-jitter", 0.3, 0.05, false}}) {
    const fs::path scene = StoneScene(name, exposure, white_balance);
    testkit::TempDir temp;
    const fs::path bundle = temp / "bundle";
    fs::copy(scene / "bundle", bundle, fs::copy_options::recursive);
    const std::string before = testkit::ReadText(bundle / kBundleFileName);
    const auto image_time = fs::last_write_time(bundle / ReadBundle(bundle).views.front().image);
    AppearanceCommandOptions options;
    options.bundle = bundle;
    const AppearanceSummary summary = RunAppearance(options);
    SCOPED_TRACE(name + std::string(": ") + summary.result.Describe());
    ASSERT_EQ(summary.result.candidates.size(), 3u);
    EXPECT_GT(summary.result.left_out_views, 0);
    if (chooses_none) {
      EXPECT_EQ(summary.result.fit.model, AppearanceModel::kNone);
      EXPECT_FALSE(summary.rewritten);
      EXPECT_EQ(testkit::ReadText(bundle / kBundleFileName), before);
    } else {
      EXPECT_NE(summary.result.fit.model, AppearanceModel::kNone);
      EXPECT_TRUE(summary.rewritten);
      const Bundle rewritten = ReadBundle(bundle);
      EXPECT_NE(rewritten.provenance.options_json.find("\"appearance\""), std::string::npos)
          << "the fit is recorded in the provenance";
      for (size_t v = 0; v < rewritten.views.size(); ++v) {
        EXPECT_TRUE(rewritten.views[v].gain.isApprox(summary.result.fit.gains[v], 1e-12));
      }
      // Scoring the models chose what the left-out photos say: a gain beats none there.
      EXPECT_GT(summary.result.candidates[1].matched_psnr_db, summary.result.candidates[0].matched_psnr_db);
    }
    EXPECT_EQ(fs::last_write_time(bundle / ReadBundle(bundle).views.front().image), image_time);
  }
}

}  // namespace
}  // namespace ulr
