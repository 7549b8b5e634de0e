// End to end: a synthetic capture (through a distorting lens) -> COLMAP -> bundle,
// compared with the exact ground truth.
#include "pipeline/reconstruct/reconstruct.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <cstdlib>
#include <fstream>
#include <map>
#include <iostream>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "io/core/error.h"
#include "io/geometry/surface_distance.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/pose_comparison.h"
#include "pipeline/progress.h"
#include "pipeline/synth/mask_errors.h"
#include "pipeline/synth/synth.h"
#include "tests/have_colmap.h"
#include "tests/shared_scene.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

using testkit::HaveColmap;

// The lens capture: the CI preset photographed through an OPENCV lens in a room, not
// in a void (with a black surround the features sit in the middle of the frame only and
// the lens, principal point and distortion, cannot be calibrated from them).
SynthOptions LensCapture() {
  SynthOptions synth;
  synth.preset = "ci";
  synth.distortion = "opencv";
  synth.background = "cluttered";
  return synth;
}

// How the lens tests reconstruct it: the planned route (auto's choice for 66 photos)
// held to the bounds the exhaustive route met (docs/benchmarks.md: both side by side);
// the exact masks, so that the proxy is of the object, not the room.
ReconstructOptions LensCaptureReconstruction(const fs::path& scene, const fs::path& tmp) {
  ReconstructOptions options;
  options.appearance.choice = AppearanceChoice::kNone;  // bounds measured without gains (appearance_fit_test.cpp fits them)
  options.photos = scene / "photos";
  options.output = tmp / "bundle";
  options.workspace = tmp / "workspace";
  options.masks = scene / "photo_masks";
  options.matcher = "plan";
  return options;
}

// The held-out test views of `bundle`, carried into the truth's frame by the similarity
// that aligns its cameras with the truth's; against those of the truth's bundle.
struct HeldOutScores {
  double truth_psnr = 0.0;
  EvalReport report;
};
HeldOutScores ScoreAgainstTheTruth(const fs::path& scene, const fs::path& bundle, const std::string& label) {
  EvalOptions eval;
  eval.bundle = scene / "bundle";
  eval.reference = scene / "test";
  HeldOutScores scores;
  scores.truth_psnr = RunEval(eval).mean_psnr_db;
  eval.bundle = bundle;
  eval.align_to = scene / "bundle";
  scores.report = RunEval(eval);
  std::cout << "held-out test views: ground-truth geometry " << scores.truth_psnr << " dB, " << label << " "
            << scores.report.mean_psnr_db << " dB, mask covered >= " << scores.report.min_coverage << "\n";
  return scores;
}

constexpr const char* kLensWorkspace = "reconstruct-ci-workspace";

// The tests below vary only the masks, which enter the stages from the masks on: they
// start from a copy of the workspace the first test made (CTest runs that one first: a
// fixture, tests/ulr_tests.cmake), or make it themselves when run alone, and check that
// nothing before the masks runs again.
ReconstructSummary ReconstructFromTheLensWorkspace(ReconstructOptions options, const fs::path& scene) {
  const fs::path shared = testkit::SharedFolder(kLensWorkspace, [&](const fs::path& dir) {
    ReconstructOptions sfm = options;
    sfm.masks = scene / "photo_masks";
    sfm.workspace = dir;
    sfm.output = options.output.parent_path() / "bundle-for-the-workspace";
    RunReconstruct(sfm);
  });
  fs::copy(shared, options.workspace, fs::copy_options::recursive);
  const ReconstructSummary summary = RunReconstruct(options);
  for (const StageTime& s : summary.stages) {
    if (s.stage != "inputs" && s.stage != "masks" && s.stage != "proxy" && s.stage != "bundle") {
      EXPECT_TRUE(s.reused) << s.stage;
    }
  }
  return summary;
}

TEST(Reconstruct, LensCaptureCamerasProxyAndHeldOutViews) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const fs::path scene = testkit::SharedScene("reconstruct-ci", LensCapture());
  const ReconstructOptions options = LensCaptureReconstruction(scene, tmp.path());
  const ReconstructSummary summary = RunReconstruct(options);
  testkit::ShareFolder(kLensWorkspace, options.workspace);
  std::cout << "features: " << summary.features << "\nmatching: " << summary.matcher << "\n";
  EXPECT_EQ(summary.matcher.rfind("plan: ", 0), 0u) << summary.matcher;
  const size_t planned = std::stoul(summary.matcher.substr(6));
  EXPECT_LT(planned * 3, static_cast<size_t>(summary.photos * (summary.photos - 1) / 2)) << summary.matcher;
  EXPECT_NE(summary.masks.find("66 named"), std::string::npos) << summary.masks;
  const Bundle rec = ReadBundle(tmp / "bundle");
  const Bundle truth = ReadBundle(scene / "bundle");
  std::cout << "registered " << summary.registered << " of " << summary.photos << "; proxy: "
            << summary.proxy_route << "\n";
  EXPECT_GE(summary.registered * 100, summary.photos * 95);

  // Cameras and proxy against the truth after a similarity alignment (`ulr eval --poses`).
  const GeometryComparison geometry = CompareGeometry(tmp / "bundle", scene / "bundle", scene / "test");
  const PoseComparison& poses = geometry.poses;
  std::cout << "camera model " << summary.camera_model << "\n" << FormatGeometryComparison(geometry);
  // The targets are 0.2 degrees and 0.5% of the radius. COLMAP's mapper is not
  // deterministic on 2 threads: the bounds leave room for its run-to-run spread and
  // still catch a lens model gone wrong (SIMPLE_RADIAL alone), COLMAP's 4 px filter, or
  // the mapper's tracks kept as they are (centres 0.37-0.43% of the radius, worst up to
  // 1.5%; filtered: 0.15-0.19%, worst 0.57-0.77%: docs/benchmarks.md, "The tracks the
  // last adjustment trusts").
  EXPECT_LE(poses.worst_rotation_deg, 0.15);
  EXPECT_LE(poses.median_center_error, 0.003 * truth.scene.radius);
  EXPECT_LE(poses.worst_center_error, 0.012 * truth.scene.radius);
  EXPECT_NE(summary.camera_model.find("OPENCV 0"), std::string::npos) << "an OPENCV lens needs OPENCV";
  EXPECT_NE(summary.tracks.find("adjusted again"), std::string::npos) << summary.tracks;

  // Proxy mesh against the ground-truth mesh: the symmetric chamfer distance between the
  // surfaces. The aim is 0.5%; the voted hull (masks as evidence) stands fuller in the
  // jug's concavities than the strict one and measures 0.9-1.2% (the strict one 0.6-0.7%:
  // docs/benchmarks.md, "Masks as evidence"); the bound adds room for the mapper's spread and
  // still fails the proxy of the masked sparse points alone (2.6%).
  ASSERT_TRUE(geometry.proxy.has_value());
  std::cout << "proxy: " << rec.mesh.faces.size() << " triangles\n";
  EXPECT_LE(geometry.proxy->Symmetric() / truth.scene.radius, 0.016);
  // Seen from the test views: the share of each mask whose proxy depth is more than 1% of
  // the radius off the truth's (along its normal), or missing. The aim is 1%; the proxy's
  // wander of 0.6-1.1% of the radius and the alignment's put 0.2-14.9% of the views'
  // masks past it (docs/benchmarks.md, "A surface from visibility"); a hole that showed the far side of
  // the jug would add its whole area.
  ASSERT_EQ(geometry.depth.size(), 8u);
  EXPECT_LE(geometry.WorstDepthWrongShare(), 0.25);

  const HeldOutScores scores = ScoreAgainstTheTruth(scene, tmp / "bundle", "reconstructed");
  const EvalReport& report = scores.report;
  // Scored after the imperfect alignment, so the pose error shows here too, though the
  // gap is mostly the proxy's. The target: within 1 dB of the ground-truth geometry in
  // every run. Measured 0.71 dB in three runs with the tracks filtered; with the
  // mapper's tracks 0.8-1.6 dB (docs/benchmarks.md, "The tracks the last
  // adjustment trusts").
  EXPECT_GT(report.mean_psnr_db, scores.truth_psnr - 1.0);
  EXPECT_GE(report.min_coverage, 0.995) << "the proxy reaches the object's outline in every test view";
  for (const StageTime& s : summary.stages) std::cout << "  stage " << s.stage << ": " << s.seconds << " s\n";
}

// The same photos with masks as people draw them: off by up to 2 px either way,
// wobbling, one in ten cut into the object.
TEST(Reconstruct, LensCaptureWithMasksAsPeopleDrawThem) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const SynthOptions synth = LensCapture();
  const fs::path scene = testkit::SharedScene("reconstruct-ci", synth);
  fs::create_directories(tmp / "drawn_masks");
  std::vector<std::string> cut;
  for (const auto& entry : fs::directory_iterator(scene / "photo_masks")) {
    const std::string name = entry.path().filename().string();  // photo_NNN.png
    const size_t i = std::stoul(name.substr(6, 3));
    MaskError error = DrawMaskError(synth.seed, i, 320);
    WriteImage(tmp / "drawn_masks" / name, ApplyMaskError(ReadImage(scene / "photo_masks" / name), error));
    if (error.Cuts()) cut.push_back(name);
  }
  ReconstructOptions drawn = LensCaptureReconstruction(scene, tmp.path());
  drawn.masks = tmp / "drawn_masks";
  const ReconstructSummary drawn_summary = ReconstructFromTheLensWorkspace(drawn, scene);
  std::cout << "drawn masks: " << drawn_summary.proxy_route << "\n";
  // The hull names the masks that cut into the object (the others overruled them).
  size_t named = 0;
  for (const std::string& name : cut) named += drawn_summary.proxy_route.find(name) != std::string::npos;
  EXPECT_GE(named * 2, std::min<size_t>(cut.size(), 5)) << "most of the cut masks are named";
  const HeldOutScores scores = ScoreAgainstTheTruth(scene, tmp / "bundle", "with drawn masks");
  const EvalReport& drawn_report = scores.report;
  // Target 1.5 dB of the ground truth and 99.5% covered: measured 1.22-1.26 dB and
  // 99.48-99.63% in three runs, 1.41 dB in another SfM (the mapper's tracks: 1.3-2.0 dB,
  // 98.7-99.6%; masks as law: 6.0 dB, the lower left of the jug cut away, 87.6%); with
  // the margin widened for the masks' wobble 1.29 dB, 99.61% (the other SfM: 99.51%);
  // with the outlines read without their wobble's order statistic 1.26 dB, 99.98%.
  EXPECT_GT(drawn_report.mean_psnr_db, scores.truth_psnr - 1.7);
  EXPECT_GE(drawn_report.min_coverage, 0.995);
}

// No masks at all: the object's masks are estimated from the photos (GrabCut seeded by
// the sparse points where the cameras look).
TEST(Reconstruct, LensCaptureWithoutMasks) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const fs::path scene = testkit::SharedScene("reconstruct-ci", LensCapture());
  ReconstructOptions bare = LensCaptureReconstruction(scene, tmp.path());
  bare.masks.clear();
  const ReconstructSummary bare_summary = ReconstructFromTheLensWorkspace(bare, scene);
  EXPECT_EQ(bare_summary.masks.rfind("estimated by GrabCut", 0), 0u) << bare_summary.masks;
  EXPECT_FALSE(ReadBundle(tmp / "bundle").views.front().mask.empty()) << "the estimates gate the views";
  const HeldOutScores scores = ScoreAgainstTheTruth(scene, tmp / "bundle", "without masks");
  const EvalReport& bare_report = scores.report;
  // Target 2.5 dB of the ground truth: measured 1.36-1.47 dB, covered 99.25-99.34%, in
  // three runs (the mapper's tracks: 1.6-2.2 dB; the sparse points where the cameras
  // look alone: 5.9 dB, the handle missing, covered 89%: docs/benchmarks.md).
  EXPECT_GT(bare_report.mean_psnr_db, scores.truth_psnr - 2.0);
  EXPECT_GE(bare_report.min_coverage, 0.985);
}

// Eight photos of one ring of the CI scene, through each route that is not the
// exhaustive one: the vocabulary tree (trained on all 8) and the plan, the plan with SIFT
// on a copy downscaled to 256 px while the poses and the bundle stay at 320x240. The
// proxy is not what this tests, and 8 photos of one ring leave it near the 100-point
// minimum (99 in one CI run): --mesh brings one (the truth's, in another frame).
TEST(Reconstruct, EachMatchingRouteAndAWorkingSizeOnEightPhotos) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  const fs::path scene = testkit::SharedScene("reconstruct-ci", LensCapture());
  testkit::TempDir tmp;
  fs::create_directories(tmp / "photos");
  fs::create_directories(tmp / "masks");
  for (int i = 6; i < 14; ++i) {  // the -22.5 degree ring, 20 degrees apart
    const std::string name = StrCat("photo_", i < 10 ? "00" : "0", i, ".png");
    fs::copy_file(scene / "photos" / name, tmp / "photos" / name);
    fs::copy_file(scene / "photo_masks" / name, tmp / "masks" / name);
  }
  struct Route {
    std::string matcher;
    int working_size;
    std::string says;
  };
  for (const Route& route : {Route{"vocab-tree", 0, "vocabulary tree trained on 8 photos"},
                             Route{"plan", 256, "plan: "}}) {
    ReconstructOptions options;
    options.appearance.choice = AppearanceChoice::kNone;  // bounds measured without gains (appearance_fit_test.cpp fits them)
    options.photos = tmp / "photos";
    options.masks = tmp / "masks";
    options.output = tmp / ("bundle-" + route.matcher);
    options.matcher = route.matcher;
    options.working_size = route.working_size;
    options.mesh = scene / "mesh_gt.ply";
    const ReconstructSummary summary = RunReconstruct(options);
    EXPECT_EQ(summary.registered, 8) << route.matcher;
    EXPECT_NE(summary.matcher.find(route.says), std::string::npos) << summary.matcher;
    if (route.working_size > 0) {
      EXPECT_NE(summary.features.find("SIFT at 256 px"), std::string::npos) << summary.features;
    }
    // Poses and the bundle in full-size pixels: the cameras' focal length near the
    // truth's (in working-size pixels it would be 256/320 of it; one ring of 8 photos
    // pins the focal length to a few percent).
    const Bundle bundle = ReadBundle(options.output);
    const Bundle truth = ReadBundle(scene / "bundle");
    ASSERT_FALSE(bundle.views.empty());
    EXPECT_EQ(bundle.views.front().camera.width, 320) << "the bundle is made from the full-size photos";
    EXPECT_NEAR(bundle.views.front().camera.fx / truth.views.front().camera.fx, 1.0, 0.15) << route.matcher;
  }

  // A workspace moved elsewhere, with the photos named another way (relative, through
  // ".."), is the same work: nothing of COLMAP's runs again.
  const fs::path moved = tmp / "moved" / "workspace";
  fs::create_directories(moved.parent_path());
  fs::rename(tmp / "bundle-plan.workspace", moved);
  ReconstructOptions again;
  again.photos = fs::relative(tmp / "moved" / ".." / "photos");
  again.masks = tmp / "masks";
  again.output = tmp / "bundle-again";
  again.workspace = moved;
  again.matcher = "plan";
  again.working_size = 256;
  again.mesh = scene / "mesh_gt.ply";
  const ReconstructSummary summary = RunReconstruct(again);
  for (const StageTime& s : summary.stages) {
    if (s.stage != "inputs" && s.stage != "proxy" && s.stage != "bundle") {
      EXPECT_TRUE(s.reused) << s.stage;
    }
  }
}

TEST(Reconstruct, TooFewPhotosIsAClearError) {
  testkit::TempDir tmp;
  fs::create_directories(tmp / "photos");
  std::ofstream(tmp / "photos/notes.txt") << "not a photo";
  ReconstructOptions options;
  options.photos = tmp / "photos";
  options.output = tmp / "bundle";
  try {
    RunReconstruct(options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no photos here"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp / "bundle"));
}

}  // namespace
}  // namespace ulr

namespace ulr {
namespace {

// Middlebury's templeR_par.txt: "name.png k11..k33 r11..r33 t1 t2 t3", P = K [R t], world
// to camera as in COLMAP. Keyed by the photo's stem, as bundles name views.
std::map<std::string, Rigid3> ReadMiddleburyPoses(const fs::path& file) {
  std::ifstream in(file);
  size_t count = 0;
  in >> count;
  std::map<std::string, Rigid3> poses;
  for (size_t i = 0; i < count; ++i) {
    std::string name;
    double k[9];
    Rigid3 pose;
    in >> name;
    for (double& v : k) in >> v;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) in >> pose.rotation(r, c);
    in >> pose.translation.x() >> pose.translation.y() >> pose.translation.z();
    if (!in) throw Error(StrCat(file.string(), ": bad line ", i + 2));
    poses[fs::path(name).stem().string()] = pose;
  }
  return poses;
}

// The collar (synth --object collar): a thin open shell of polished gold between engraved
// bands, so the sparse points are few (about 900 at this size) and missing on the polish,
// with masks as people draw them. Poisson over the points and the hull's fill, and the
// surface where the rays' free space ends, from one SfM (the proxy stage alone reruns).
TEST(Reconstruct, CollarVisibilitySurfaceAgainstPoisson) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  SynthOptions synth;
  synth.preset = "ci";
  synth.object = "collar";
  synth.photo_masks = "realistic";
  const fs::path scene = testkit::SharedScene("reconstruct-collar", synth);
  ReconstructOptions options;
  options.appearance.choice = AppearanceChoice::kNone;  // bounds measured without gains (appearance_fit_test.cpp fits them)
  options.photos = scene / "photos";
  options.masks = scene / "photo_masks";
  options.output = tmp / "poisson";
  options.workspace = tmp / "workspace";
  options.surface = ProxySurface::kPoisson;
  const ReconstructSummary poisson = RunReconstruct(options);
  EXPECT_TRUE(poisson.surface_choice.empty()) << poisson.surface_choice;
  EXPECT_GE(poisson.registered * 100, poisson.photos * 80) << "glossy: SfM keeps most photos";
  options.output = tmp / "visibility";
  options.surface = ProxySurface::kVisibility;
  const ReconstructSummary visibility = RunReconstruct(options);
  for (const StageTime& s : visibility.stages) {
    if (s.stage != "inputs" && s.stage != "proxy" && s.stage != "bundle") {
      EXPECT_TRUE(s.reused) << s.stage;
    }
  }
  EXPECT_NE(visibility.proxy_route.find("visibility cut"), std::string::npos) << visibility.proxy_route;
  const HeldOutScores ours = ScoreAgainstTheTruth(scene, tmp / "visibility", "visibility cut");
  const HeldOutScores theirs = ScoreAgainstTheTruth(scene, tmp / "poisson", "poisson");
  const GeometryComparison cut = CompareGeometry(tmp / "visibility", scene / "bundle", scene / "test");
  std::cout << "visibility: " << visibility.proxy_route << "\n" << FormatGeometryComparison(cut) << "poisson:\n"
            << FormatGeometryComparison(CompareGeometry(tmp / "poisson", scene / "bundle", scene / "test"));
  // Measured: truth 21.24 dB; Poisson 17.90-18.08 dB (the cavity under the collar filled
  // with a sheet), the cut 18.81-18.92 dB, both 99.8-100% covered, in four SfMs; in a
  // fifth, whose mapper first placed 41 of the 66 photos, 15.21 against 15.71 dB, both
  // 94-95% covered (docs/benchmarks.md, "A surface from visibility"). The SfM sets the coverage; the cut
  // must reach what Poisson reaches.
  EXPECT_GT(ours.report.mean_psnr_db, theirs.report.mean_psnr_db + 0.3);
  EXPECT_GE(ours.report.min_coverage, theirs.report.min_coverage - 0.005);
  EXPECT_EQ(cut.depth.size(), 8u);

  // auto makes both and keeps one of them as it was, whichever its photos prefer.
  options.output = tmp / "auto";
  options.surface = ProxySurface::kAuto;
  const ReconstructSummary chosen = RunReconstruct(options);
  std::cout << "auto: " << chosen.surface_choice << "\n";
  EXPECT_NE(chosen.surface_choice.find("of its own photos left out"), std::string::npos) << chosen.surface_choice;
  const bool took_the_cut = chosen.surface_choice.rfind("visibility, by ", 0) == 0;
  EXPECT_EQ(chosen.proxy_route, took_the_cut ? visibility.proxy_route : poisson.proxy_route);
  // In the frame before re-centring (the origins may differ). poisson_mesher ran again
  // for this run's stage, so Poisson's faces may come in another order: compared as surfaces.
  const auto unrecentred = [](const Bundle& b) {
    TriangleMesh mesh = b.mesh;
    for (Eigen::Vector3d& v : mesh.vertices) v += b.origin;
    return mesh;
  };
  const TriangleMesh kept = unrecentred(ReadBundle(tmp / "auto"));
  const Bundle same = ReadBundle(tmp / (took_the_cut ? "visibility" : "poisson"));
  const TriangleMesh other = unrecentred(ReadBundle(tmp / (took_the_cut ? "poisson" : "visibility")));
  const double to_same = MeasureChamfer(kept, unrecentred(same)).Symmetric();
  EXPECT_LT(to_same, 1e-4 * same.scene.radius);
  EXPECT_LT(to_same, 0.01 * MeasureChamfer(kept, other).Symmetric());
  const Bundle kept_bundle = ReadBundle(tmp / "auto");
  EXPECT_EQ(nlohmann::json::parse(kept_bundle.provenance.options_json).at("surface_choice"), chosen.surface_choice);
}

// A real capture with measured cameras: 47 photos (640x480) on a ring around a plaster
// temple, on a black background, of which the test takes every other one.
TEST(Reconstruct, MiddleburyTempleRingAgainstItsMeasuredCameras) {
  const fs::path data = fs::path(ULR_SOURCE_DIR) / "../shared/data/middlebury-templeRing";
  if (!fs::exists(data / "templeR_par.txt")) GTEST_SKIP() << "no " << data << " (optional test data)";
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  // Every other photo of the ring (24 of 47, 15 degrees apart): the ring's real photos
  // and measured cameras still, at a quarter of the matching (276 pairs, not 1081), to
  // shorten CI (docs/benchmarks.md, Middlebury templeRing).
  const fs::path photos = tmp / "photos";
  fs::create_directories(photos);
  int turned_expected = 0;
  for (int i = 1; i <= 47; i += 2) {
    const std::string name = StrCat("templeR", std::string(i < 10 ? "000" : "00"), i, ".png");
    fs::copy_file(data / name, photos / name);
    turned_expected += name >= "templeR0032";
  }
  ReconstructOptions options;
  options.appearance.choice = AppearanceChoice::kNone;  // bounds measured without gains (appearance_fit_test.cpp fits them)
  options.photos = photos;
  options.output = tmp / "bundle";
  // The poses are what this tests: no masks estimated (30 s of GrabCut on these 24
  // photos; what it makes of them is in docs/benchmarks.md, "No masks").
  options.estimate_masks = false;
  const ReconstructSummary summary = RunReconstruct(options);
  std::map<std::string, Rigid3> reference = ReadMiddleburyPoses(data / "templeR_par.txt");
  std::erase_if(reference, [&](const auto& entry) { return !fs::exists(photos / (entry.first + ".png")); });
  const std::map<std::string, Rigid3> model = ReadCameraPoses(tmp / "bundle").cam_from_world;
  const PoseComparison c = ComparePoses(model, reference);
  // Errors relative to the ring's radius (mean camera distance from the ring's centre).
  Vector3d mean = Vector3d::Zero();
  for (const auto& [name, pose] : reference) mean += CameraCenter(pose);
  mean /= static_cast<double>(reference.size());
  double ring = 0;
  for (const auto& [name, pose] : reference) ring += (CameraCenter(pose) - mean).norm();
  ring /= static_cast<double>(reference.size());
  std::cout << "templeRing: registered " << summary.registered << " of " << summary.photos << "; camera model "
            << summary.camera_model << "\n" << FormatPoseComparison(c, ring) << "(centre errors relative to the "
            << "ring radius " << ring << ")\n";
  for (const StageTime& s : summary.stages) std::cout << "  stage " << s.stage << ": " << s.seconds << " s\n";
  EXPECT_GE(summary.registered * 100, summary.photos * 95);
  // Measured 0.08% and 0.34% with the tracks filtered (0.155% and 0.54% before).
  EXPECT_LE(c.median_center_error, 0.004 * ring);
  EXPECT_LE(c.worst_center_error, 0.012 * ring);
  EXPECT_NE(summary.tracks.find("adjusted again"), std::string::npos) << summary.tracks;

  // templeR0032-0047 come out turned 180 degrees about their optical axes, centres right:
  // in this copy of the data those photos are stored upside down relative to their
  // calibration (Middlebury's note on views that "appear upside-down"). Undo that turn,
  // then everything else must agree: the remaining error is a tilt common to all views
  // (the true principal point is 18 px off centre, which one ring of a black-background
  // capture cannot tell from a tilt, so SIMPLE_RADIAL keeps the centre and OPENCV, which
  // moved it the wrong way, is rejected) plus a small spread.
  const Eigen::Matrix3d half_turn = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  int turned = 0;
  std::vector<double> errors;
  for (const PoseError& e : c.views) {
    const Eigen::Matrix3d aligned = c.reference_from_model.CamFromReference(model.at(e.name)).rotation;
    Eigen::Matrix3d residual = reference.at(e.name).rotation * aligned.transpose();
    if (e.rotation_deg > 90.0) {
      residual = half_turn * residual;
      ++turned;
      EXPECT_GE(e.name, "templeR0032");
    }
    errors.push_back(Eigen::AngleAxisd(residual).angle() * 180.0 / M_PI);
  }
  std::sort(errors.begin(), errors.end());
  std::cout << "after undoing the half turn of " << turned << " views: median rotation error "
            << errors[errors.size() / 2] << " deg, worst " << errors.back() << " deg\n";
  EXPECT_EQ(turned, turned_expected);
  // Measured median 0.76-0.82 deg, worst 0.92-0.95 deg. A principal point the last
  // adjustment lets wander (which the model selection refused) tilts every view: 1.43 /
  // 1.53 deg (docs/benchmarks.md, "The tracks the last adjustment trusts").
  EXPECT_LE(errors[errors.size() / 2], 1.1);
  EXPECT_LE(errors.back(), 1.3);
}

}  // namespace
}  // namespace ulr
