// Choosing a proxy by the bundle's own photos, on a synthetic scene with its true mesh.
#include "pipeline/eval/proxy_choice.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <set>

#include "io/bundle/bundle.h"
#include "io/core/error.h"
#include "pipeline/progress.h"
#include "tests/shared_scene.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// The glossy jug on the CI rings at 160 px, as the lumigraph tests read it.
fs::path JugBundle() { return testkit::DenseJugScene() / "bundle"; }

// The mesh scaled about the local origin: a proxy off by (1 - scale) of the radius.
TriangleMesh Scaled(TriangleMesh mesh, double scale) {
  for (Eigen::Vector3d& v : mesh.vertices) v *= scale;
  return mesh;
}

// A copy of the bundle in `dir` (photos linked) whose mesh is `mesh` (local frame).
fs::path CopyWithMesh(const fs::path& dir, const fs::path& copy, const TriangleMesh& mesh) {
  fs::create_directories(copy);
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const fs::path relative = fs::relative(entry.path(), dir);
    if (entry.is_directory()) {
      fs::create_directories(copy / relative);
    } else if (relative != "bundle.json" && relative != "mesh.ply") {
      fs::create_hard_link(entry.path(), copy / relative);
    }
  }
  Bundle bundle = ReadBundle(dir);
  bundle.mesh = mesh;
  bundle.provenance.options_json = R"({"proxy": "the written route"})";
  WriteBundle(bundle, copy);
  return copy;
}

// `mesh` as a bundle-making command holds it: before the bundle's re-centring.
TriangleMesh InTheFrameBefore(TriangleMesh mesh, const Bundle& bundle) {
  for (Eigen::Vector3d& v : mesh.vertices) v += bundle.origin;
  return mesh;
}

double LargestVertexDistance(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.vertices.size() != b.vertices.size()) return 1e300;
  double largest = 0.0;
  for (size_t i = 0; i < a.vertices.size(); ++i) largest = std::max(largest, (a.vertices[i] - b.vertices[i]).norm());
  return largest;
}

TEST(ProxyChoice, LeftOutViewsAreSpreadOverTheCaptureAndCapped) {
  ProxyChoiceOptions options;
  options.every = 6;
  options.max_views = 12;
  const std::vector<size_t> some = LeftOutViews(36, options);
  ASSERT_EQ(some.size(), 6u);
  EXPECT_EQ(std::set<size_t>(some.begin(), some.end()).size(), some.size());
  EXPECT_EQ(some.front(), 3u);  // half a step in
  EXPECT_EQ(some.back(), 33u);
  EXPECT_EQ(LeftOutViews(600, options).size(), 12u);
  const std::vector<size_t> capped = LeftOutViews(600, options);
  EXPECT_GT(capped.back(), 550u);  // the cap spreads them, it does not take the first ones
  EXPECT_TRUE(LeftOutViews(11, options).empty());
  EXPECT_EQ(LeftOutViews(12, options).size(), 2u);
  options.every = 1;
  EXPECT_THROW(LeftOutViews(36, options), Error);
}

TEST(ProxyChoice, TheTrueProxyWinsWhicheverCandidateComesFirst) {
  Progress::SetQuiet(true);
  const fs::path dir = JugBundle();
  const Bundle bundle = ReadBundle(dir);
  const TriangleMesh truth = bundle.mesh;
  const TriangleMesh shrunk = Scaled(truth, 0.9);
  const ProxyChoice first = ChooseProxyBySourcePhotos(bundle, dir, {{"truth", &truth}, {"shrunk", &shrunk}});
  ASSERT_EQ(first.scores.size(), 2u);
  EXPECT_EQ(first.chosen, 0u) << first.Describe();
  EXPECT_GT(first.scores[0].mean_psnr_db, first.scores[1].mean_psnr_db + 1.0) << first.Describe();
  EXPECT_GE(first.views, 2);
  const ProxyChoice second = ChooseProxyBySourcePhotos(bundle, dir, {{"shrunk", &shrunk}, {"truth", &truth}});
  EXPECT_EQ(second.chosen, 1u) << second.Describe();
  // The same views, the same renders: the scores do not depend on the order.
  EXPECT_DOUBLE_EQ(second.scores[1].mean_psnr_db, first.scores[0].mean_psnr_db);
  EXPECT_NE(second.Describe().find("truth, by "), std::string::npos) << second.Describe();
}

TEST(ProxyChoice, TheFirstStaysWhenThePhotosCannotTellThemApart) {
  Progress::SetQuiet(true);
  const fs::path dir = JugBundle();
  Bundle bundle = ReadBundle(dir);
  const TriangleMesh truth = bundle.mesh;
  const TriangleMesh nearly = Scaled(truth, 1.0 + 1e-7);
  const ProxyChoice choice = ChooseProxyBySourcePhotos(bundle, dir, {{"truth", &truth}, {"nearly", &nearly}});
  EXPECT_EQ(choice.chosen, 0u) << choice.Describe();
  EXPECT_NEAR(choice.scores[0].mean_psnr_db, choice.scores[1].mean_psnr_db, 0.1 * ProxyChoiceOptions{}.margin_db);
}

TEST(ProxyChoice, NeverReadsTheHeldOutViews) {
  Progress::SetQuiet(true);
  const fs::path dir = JugBundle();
  Bundle bundle = ReadBundle(dir);
  // Held-out views whose files do not exist: reading one would throw.
  BundleView ghost = bundle.views.front();
  ghost.name = "ghost";
  ghost.image = "no-such-photo.png";
  ghost.mask = "no-such-mask.png";
  bundle.heldout_views = {ghost, ghost};
  const TriangleMesh truth = bundle.mesh;
  EXPECT_NO_THROW(ChooseProxyBySourcePhotos(bundle, dir, {{"truth", &truth}}));
}

TEST(ProxyChoice, TooFewViewsToLeaveAnyOutIsAnError) {
  Progress::SetQuiet(true);
  const fs::path dir = JugBundle();
  Bundle bundle = ReadBundle(dir);
  bundle.views.resize(5);
  const TriangleMesh truth = bundle.mesh;
  try {
    ChooseProxyBySourcePhotos(bundle, dir, {{"truth", &truth}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("5 views are too few"), std::string::npos) << e.what();
  }
}

TEST(ProxyChoice, ABundleKeepsTheAlternativeOnlyWhereItsPhotosPreferIt) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const fs::path dir = JugBundle();
  const Bundle original = ReadBundle(dir);
  const TriangleMesh truth = original.mesh;
  const TriangleMesh shrunk = Scaled(truth, 0.9);

  // Written with the wrong mesh: the true one, offered beside it, replaces it.
  const fs::path wrong = CopyWithMesh(dir, tmp / "wrong", shrunk);
  std::string route = "the written route";
  const std::string said =
      KeepTheProxyThePhotosPrefer(wrong, "shrunk", {"truth", InTheFrameBefore(truth, original), "the truth's route"}, route);
  const Bundle replaced = ReadBundle(wrong);
  EXPECT_LT(LargestVertexDistance(replaced.mesh, truth), 1e-9 * original.scene.radius);
  EXPECT_EQ(route, "the truth's route");
  double farthest = 0.0;  // the scene's sphere is the new mesh's, about the same centre
  for (const Eigen::Vector3d& v : replaced.mesh.vertices) farthest = std::max(farthest, (v - replaced.scene.center).norm());
  EXPECT_NEAR(replaced.scene.radius, farthest, 1e-9 * farthest);
  EXPECT_EQ(replaced.scene.center, original.scene.center);
  const nlohmann::json recorded = nlohmann::json::parse(replaced.provenance.options_json);
  EXPECT_EQ(recorded.at("proxy"), "the truth's route");
  EXPECT_EQ(recorded.at("surface_choice"), said);
  EXPECT_EQ(said.rfind("truth, by ", 0), 0u) << said;

  // Written with the right one: the wrong alternative changes nothing but the record.
  const fs::path right = CopyWithMesh(dir, tmp / "right", truth);
  route = "the written route";
  const std::string kept =
      KeepTheProxyThePhotosPrefer(right, "truth", {"shrunk", InTheFrameBefore(shrunk, original), "the shrunk route"}, route);
  const Bundle unchanged = ReadBundle(right);
  EXPECT_EQ(LargestVertexDistance(unchanged.mesh, truth), 0.0);
  EXPECT_EQ(route, "the written route");
  EXPECT_EQ(nlohmann::json::parse(unchanged.provenance.options_json).at("proxy"), "the written route");
  EXPECT_EQ(kept.rfind("truth, by ", 0), 0u) << kept;
}

TEST(ProxyChoice, WhereThePhotosCannotChooseTheWrittenProxyStaysAndTheReasonIsSaid) {
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const fs::path dir = JugBundle();
  const Bundle original = ReadBundle(dir);
  const fs::path few = CopyWithMesh(dir, tmp / "few", original.mesh);
  Bundle five = ReadBundle(few);
  five.views.resize(5);
  WriteBundle(five, few);
  std::string route = "the written route";
  const std::string said = KeepTheProxyThePhotosPrefer(
      few, "poisson", {"visibility", InTheFrameBefore(Scaled(original.mesh, 0.9), original), "cut"}, route);
  EXPECT_NE(said.find("poisson (the photos could not choose: "), std::string::npos) << said;
  EXPECT_EQ(route, "the written route");
  EXPECT_EQ(LargestVertexDistance(ReadBundle(few).mesh, original.mesh), 0.0);
}

}  // namespace
}  // namespace ulr
