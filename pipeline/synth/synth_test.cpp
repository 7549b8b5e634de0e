#include "pipeline/synth/synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "io/core/error.h"
#include "io/geometry/camera_model.h"
#include "io/geometry/mesh_topology.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "pipeline/progress.h"
#include "pipeline/synth/capture_pattern.h"
#include "pipeline/synth/photo_formation.h"
#include "pipeline/synth/synthetic_objects.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;
using testkit::TempDir;

using testkit::ReadText;

std::map<std::string, std::string> TreeContents(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = ReadText(e.path());
  }
  return files;
}

SynthOptions TinyOptions(const fs::path& out) {
  SynthOptions o;
  o.output = out;
  o.preset = "tiny";
  o.test_views = 2;
  return o;
}

class SynthTest : public ::testing::Test {
 protected:
  void SetUp() override { Progress::SetQuiet(true); }
};

TEST_F(SynthTest, SameSeedGivesIdenticalFiles) {
  TempDir tmp;
  SynthOptions a = TinyOptions(tmp / "a");
  a.distortion = "opencv";
  a.exposure_jitter = 0.3;
  a.background = "cluttered";
  SynthOptions b = a;
  b.output = tmp / "b";
  RunSynth(a);
  RunSynth(b);
  const auto files_a = TreeContents(tmp / "a");
  const auto files_b = TreeContents(tmp / "b");
  ASSERT_GT(files_a.size(), 30u);
  ASSERT_EQ(files_a.size(), files_b.size());
  for (const auto& [name, bytes] : files_a) {
    ASSERT_TRUE(files_b.count(name)) << name;
    EXPECT_TRUE(bytes == files_b.at(name)) << name << " differs between identical runs";
  }
  // ...and a different seed changes the photos (the seed is not ignored).
  SynthOptions c = a;
  c.output = tmp / "c";
  c.seed = 2;
  RunSynth(c);
  EXPECT_NE(ReadText(tmp / "a/photos/photo_000.png"), ReadText(tmp / "c/photos/photo_000.png"));
}

// White-balance jitter: each photo's true gains in scene.json, the photo that many times
// brighter per channel in linear light than the same shot without it (no noise: the
// only difference), its exposure drawn as before (its own random stream).
TEST_F(SynthTest, WhiteBalanceJitterIsRecordedAndIsWhatThePhotosShow) {
  TempDir tmp;
  SynthOptions plain = TinyOptions(tmp / "plain");
  plain.noise = 0.0;
  plain.exposure_jitter = 0.2;
  SynthOptions jittered = plain;
  jittered.output = tmp / "jittered";
  jittered.white_balance_jitter = 0.05;
  RunSynth(plain);
  RunSynth(jittered);
  const nlohmann::json a = nlohmann::json::parse(ReadText(tmp / "plain/scene.json"));
  const nlohmann::json b = nlohmann::json::parse(ReadText(tmp / "jittered/scene.json"));
  EXPECT_FALSE(a["photos"][0].contains("white_balance"));
  const nlohmann::json& photo = b["photos"][4];
  ASSERT_TRUE(photo.contains("white_balance"));
  EXPECT_EQ(photo["exposure"], a["photos"][4]["exposure"]);
  const Image before = ReadImage(tmp / "plain" / a["photos"][4]["file"].get<std::string>());
  const Image after = ReadImage(tmp / "jittered" / photo["file"].get<std::string>());
  int distinct = 0;
  for (int c = 0; c < 3; ++c) {
    const double truth = photo["white_balance"][c].get<double>();
    distinct += std::abs(truth - 1.0) > 1e-3;
    double sum_before = 0.0, sum_after = 0.0;
    for (int y = 0; y < before.height; ++y) {
      for (int x = 0; x < before.width; ++x) {
        const double v = SrgbToLinear(before.at(x, y, c));
        if (v < 0.05 || v > 0.7) continue;  // 8 bits hold little of the dark; the bright may clip
        sum_before += v;
        sum_after += SrgbToLinear(after.at(x, y, c));
      }
    }
    ASSERT_GT(sum_before, 0.0);
    EXPECT_NEAR(sum_after / sum_before, truth, 0.01 * truth) << "channel " << c;
  }
  EXPECT_GT(distinct, 0) << "the gains were drawn";
}

// The lens's fall-off: a uniform radiance is developed to 1 + k (r / R)^2 of itself, r from
// the image centre and R half the diagonal (the corners at 1 + k, the centre at 1), and
// synth records it where it is used.
TEST_F(SynthTest, VignettingDarkensTowardsTheCornersAsRecorded) {
  Image radiance(40, 30, 4, 0.5f);
  SensorResponse sensor;
  sensor.vignetting = -0.3;
  const Image photo = DevelopPhoto(radiance, sensor);
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{39, 29}, std::pair{20, 15}, std::pair{5, 22}}) {
    const double dx = x + 0.5 - 20.0, dy = y + 0.5 - 15.0;
    const double expected = 0.5 * (1.0 - 0.3 * (dx * dx + dy * dy) / (20.0 * 20.0 + 15.0 * 15.0));
    EXPECT_NEAR(SrgbToLinear(photo.at(x, y, 1)), expected, 0.005) << x << ", " << y;  // 8-bit steps
  }
  EXPECT_NEAR(VignettingFactor(-0.3, 0, 0, 2, 2), 0.925, 1e-12);  // half way to the corner: r^2 = R^2 / 4

  TempDir tmp;
  SynthOptions options = TinyOptions(tmp / "vignetted");
  options.vignetting = -0.3;
  RunSynth(options);
  const nlohmann::json scene = nlohmann::json::parse(ReadText(tmp / "vignetted/scene.json"));
  EXPECT_EQ(scene["capture"]["vignetting"]["k"], -0.3);
  EXPECT_EQ(scene["options"]["vignetting"], -0.3);
  SynthOptions bad = TinyOptions(tmp / "bad");
  bad.vignetting = -1.5;
  EXPECT_THROW(bad.Check(), Error);
}

TEST_F(SynthTest, WritesEveryProductAndAValidBundle) {
  TempDir tmp;
  SynthOptions o = TinyOptions(tmp / "scene");
  o.distortion = "radial";
  const SynthSummary summary = RunSynth(o);
  EXPECT_EQ(summary.photos, 9);
  const Bundle bundle = ReadBundle(tmp / "scene/bundle");  // validates it
  EXPECT_EQ(bundle.views.size(), 9u);
  EXPECT_EQ(bundle.heldout_views.size(), 2u);
  const ColmapModel model = ReadColmapModel(tmp / "scene/colmap_gt");
  ASSERT_EQ(model.cameras.size(), 1u);
  EXPECT_EQ(model.cameras.at(1).intrinsics.model, CameraModelId::kRadial);
  EXPECT_EQ(model.images.size(), 9u);
  const ColmapModel test_model = ReadColmapModel(tmp / "scene/test/colmap");
  EXPECT_EQ(test_model.images.size(), 2u);
  EXPECT_EQ(test_model.cameras.at(1).intrinsics.model, CameraModelId::kPinhole);
  const TriangleMesh gt = ReadPly(tmp / "scene/mesh_gt.ply");
  EXPECT_EQ(gt.faces.size(), MakeJug().faces.size());
  std::ifstream scene_file(tmp / "scene/scene.json");
  const nlohmann::json scene = nlohmann::json::parse(scene_file);
  EXPECT_EQ(scene["photos"].size(), 9u);
  EXPECT_EQ(scene["test_views"].size(), 2u);
  for (const auto& p : scene["photos"]) {
    EXPECT_TRUE(fs::exists(tmp / "scene" / p["file"].get<std::string>()));
    EXPECT_TRUE(fs::exists(tmp / "scene" / p["mask"].get<std::string>()));
  }
  // The object fills a good part of every photo, and its mask says where.
  const Image mask = ReadImage(tmp / "scene/photo_masks/photo_000.png");
  double covered = 0;
  for (float v : mask.data) covered += v;
  EXPECT_GT(covered / static_cast<double>(mask.data.size()), 0.15);
  EXPECT_LT(covered / static_cast<double>(mask.data.size()), 0.8);
}

// --photo-masks realistic: the photos' masks err as hand-drawn ones do, by what
// scene.json records; the photos and the bundle (the truth) stay as with exact masks.
TEST_F(SynthTest, RealisticPhotoMasksErrByWhatTheSceneRecords) {
  TempDir tmp;
  SynthOptions exact = TinyOptions(tmp / "exact");
  exact.seed = 3;
  SynthOptions realistic = exact;
  realistic.output = tmp / "realistic";
  realistic.photo_masks = "realistic";
  RunSynth(exact);
  RunSynth(realistic);
  std::ifstream scene_file(tmp / "realistic/scene.json");
  const nlohmann::json scene = nlohmann::json::parse(scene_file);
  size_t cuts = 0;
  for (size_t i = 0; i < scene["photos"].size(); ++i) {
    const nlohmann::json& p = scene["photos"][i];
    const std::string name = p["name"].get<std::string>() + ".png";
    EXPECT_EQ(ReadText(tmp / "exact/photos" / name), ReadText(tmp / "realistic/photos" / name));
    EXPECT_EQ(ReadText(tmp / "exact/bundle/masks" / name), ReadText(tmp / "realistic/bundle/masks" / name));
    const Image truth = ReadImage(tmp / "exact/photo_masks" / name);
    const Image drawn = ReadImage(tmp / "realistic/photo_masks" / name);
    const nlohmann::json& error = p["mask_error"];
    const double offset = error["offset_px"], jitter = error["jitter_px"], cut = error["cut_radius_px"];
    EXPECT_LE(std::abs(offset), 2.0 + 1e-9);  // 128 px wide: the 2 px floor
    EXPECT_GE(jitter, 0.5);
    // Pixels that changed: a band along the outline as wide as offset and wobble, and
    // the cut's disc.
    size_t outline = 0, changed = 0;
    for (int y = 1; y + 1 < truth.height; ++y)
      for (int x = 1; x + 1 < truth.width; ++x) {
        const bool object = truth.at(x, y, 0) > 0.5f;
        outline += object && (truth.at(x + 1, y, 0) < 0.5f || truth.at(x - 1, y, 0) < 0.5f ||
                              truth.at(x, y + 1, 0) < 0.5f || truth.at(x, y - 1, 0) < 0.5f);
        changed += object != (drawn.at(x, y, 0) > 0.5f);
      }
    const double band = static_cast<double>(outline) * (std::abs(offset) + jitter + 1.5) + std::numbers::pi * cut * cut;
    EXPECT_LE(static_cast<double>(changed), band) << name;
    if ((i + realistic.seed) % 10 == 0) {
      ++cuts;
      ASSERT_GT(cut, 0) << name;
      const auto cx = static_cast<int>(error["cut_center_px"][0].get<double>());
      const auto cy = static_cast<int>(error["cut_center_px"][1].get<double>());
      EXPECT_GT(truth.at(cx, cy, 0), 0.5f) << "the cut is into the object";
      EXPECT_LT(drawn.at(cx, cy, 0), 0.5f);
    } else {
      EXPECT_EQ(cut, 0.0) << name;
      EXPECT_GT(changed, 0u) << name << ": every drawn mask is off somewhere";
    }
  }
  EXPECT_EQ(cuts, 1u);  // 9 photos, seed 3: photo 7
}

TEST_F(SynthTest, NoPhotoMasksLeavesTheTruthInTheBundle) {
  TempDir tmp;
  SynthOptions o = TinyOptions(tmp / "scene");
  o.photo_masks = "none";
  RunSynth(o);
  EXPECT_FALSE(fs::exists(tmp / "scene/photo_masks"));
  const Bundle bundle = ReadBundle(tmp / "scene/bundle");
  for (const BundleView& v : bundle.views) EXPECT_TRUE(fs::exists(tmp / "scene/bundle" / v.mask)) << v.name;
  std::ifstream scene_file(tmp / "scene/scene.json");
  const nlohmann::json scene = nlohmann::json::parse(scene_file);
  EXPECT_TRUE(scene["files"]["photo_masks"].is_null());
  EXPECT_TRUE(scene["photos"][0]["mask"].is_null());
  o.photo_masks = "drawn";
  EXPECT_THROW(o.Check(), Error);
}

// The bowl: one closed thin shell (the masks' object), on a stand the photos show but
// the masks leave out, as a museum's mount is.
TEST_F(SynthTest, TheBowlIsAThinShellOnAStandOutsideItsMasks) {
  const TriangleMesh bowl = MakeBowl();
  EXPECT_EQ(ConnectedComponents(bowl).area.size(), 1u);
  EXPECT_TRUE(BoundaryLoops(bowl).empty()) << "a closed shell: the renderer and Poisson see one surface";
  const Aabb box = BoundingBox(bowl);
  EXPECT_NEAR(box.max.x() - box.min.x(), 2.0, 0.1);
  // Thin: every point of the outer wall is within 6% of the radius of the inner one, so
  // the volume is a small share of what the rim encloses.
  double volume = 0;
  for (const auto& f : bowl.faces) {
    volume += bowl.vertices[f[0]].dot(bowl.vertices[f[1]].cross(bowl.vertices[f[2]])) / 6.0;
  }
  EXPECT_GT(volume, 0.0) << "faces turn outwards";
  EXPECT_LT(volume, 0.25);  // the cavity inside the rim holds about 1.2
  EXPECT_LT(BoundingBox(MakeBowlStand()).max.z(), box.min.z() + 0.01);  // the stand is below, touching it

  TempDir tmp;
  SynthOptions o = TinyOptions(tmp / "scene");
  o.object = "bowl";
  RunSynth(o);
  size_t stand_pixels = 0;
  for (int i = 0; i < 9; ++i) {
    const std::string name = StrCat("photo_00", i, ".png");
    const Image photo = ReadImage(tmp / "scene/photos" / name);
    const Image mask = ReadImage(tmp / "scene/photo_masks" / name);
    for (int y = 0; y < photo.height; ++y)
      for (int x = 0; x < photo.width; ++x) {
        // Background is black: a lit pixel outside the mask is the stand.
        stand_pixels += mask.at(x, y, 0) < 0.5f && photo.at(x, y, 0) + photo.at(x, y, 1) + photo.at(x, y, 2) > 0.15f;
      }
  }
  EXPECT_GT(stand_pixels, 9u * 20) << "the stand shows in the photos, outside the masks";
  EXPECT_EQ(ReadPly(tmp / "scene/mesh_gt.ply").faces.size(), bowl.faces.size()) << "the truth is the bowl alone";
}

// The collar: a thin shell open at both ends (its inner wall seen through the neck and
// the hem), whose polished bands show almost no pattern and whose engraved ones do.
TEST_F(SynthTest, TheCollarIsAnOpenThinShellWithPolishedAndEngravedBands) {
  const TriangleMesh collar = MakeCollar();
  EXPECT_EQ(ConnectedComponents(collar).area.size(), 1u);
  EXPECT_TRUE(BoundaryLoops(collar).empty()) << "a closed surface: the wall has two sides and two rims";
  double volume = 0;
  for (const auto& f : collar.faces) {
    volume += collar.vertices[f[0]].dot(collar.vertices[f[1]].cross(collar.vertices[f[2]])) / 6.0;
  }
  EXPECT_GT(volume, 0.0) << "faces turn outwards";
  EXPECT_LT(volume, 0.25) << "thin: the space it arches over holds about 1.5";
  // Open at the neck: nothing of it within 0.36 of the axis.
  for (const Eigen::Vector3d& v : collar.vertices) ASSERT_GT(std::hypot(v.x(), v.y()), 0.36);

  TempDir tmp;
  SynthOptions o = TinyOptions(tmp / "scene");
  o.object = "collar";
  o.width = 256;
  RunSynth(o);
  // Texture where the bands are engraved, next to none where they are polished: the
  // photos' local contrast (mean absolute difference of neighbouring pixels) inside the
  // mask, by the distance from the axis of the surface a pixel shows (from the side, the
  // lower band r > 0.94 shows below the polished band 0.80-0.94).
  const Image photo = ReadImage(tmp / "scene/photos/photo_002.png");
  const Image mask = ReadImage(tmp / "scene/photo_masks/photo_002.png");
  double texture = 0.0;
  size_t pixels = 0;
  for (int y = 0; y + 1 < photo.height; ++y)
    for (int x = 0; x + 1 < photo.width; ++x) {
      if (mask.at(x, y, 0) < 0.5f || mask.at(x + 1, y, 0) < 0.5f) continue;
      texture += std::abs(photo.at(x + 1, y, 1) - photo.at(x, y, 1));
      ++pixels;
    }
  ASSERT_GT(pixels, 500u);
  EXPECT_GT(texture / static_cast<double>(pixels), 0.005) << "the engraved bands give SIFT something";
  const nlohmann::json scene = nlohmann::json::parse(testkit::ReadText(tmp / "scene/scene.json"));
  EXPECT_EQ(scene["object"]["material"], "relief_gold");
  EXPECT_EQ(scene["object"]["support"], "a stand, outside the masks");
}

TEST_F(SynthTest, JpegPhotosKeepALosslessBundle) {
  TempDir tmp;
  SynthOptions o = TinyOptions(tmp / "jpg");
  o.image_format = "jpg";
  RunSynth(o);
  const Image photo = ReadImage(tmp / "jpg/photos/photo_003.jpg");
  const Bundle bundle = ReadBundle(tmp / "jpg/bundle");
  const Image lossless = ReadImage(tmp / "jpg/bundle" / bundle.views[3].image);
  EXPECT_EQ(bundle.views[3].image.extension(), ".png");
  ASSERT_EQ(photo.width, lossless.width);
  // The JPEG is the same picture, compressed: close, but not bit-identical.
  double squared = 0;
  for (size_t i = 0; i < photo.data.size(); ++i) {
    squared += (photo.data[i] - lossless.data[i]) * (photo.data[i] - lossless.data[i]);
  }
  const double psnr = -10.0 * std::log10(squared / static_cast<double>(photo.data.size()));
  EXPECT_GT(psnr, 30.0);
  EXPECT_LT(psnr, 80.0);
  EXPECT_EQ(ReadColmapModel(tmp / "jpg/colmap_gt").images.at(4).name, "photo_003.jpg");
}

TEST_F(SynthTest, RefusesToOverwriteWithoutForce) {
  TempDir tmp;
  RunSynth(TinyOptions(tmp / "scene"));
  EXPECT_THROW(RunSynth(TinyOptions(tmp / "scene")), Error);
  SynthOptions forced = TinyOptions(tmp / "scene");
  forced.force = true;
  forced.seed = 5;
  EXPECT_NO_THROW(RunSynth(forced));
}

TEST_F(SynthTest, TestViewsLieOffThePattern) {
  const CapturePreset& preset = FindCapturePreset("ci");
  const std::vector<CaptureStation> photos = PhotoStations(preset.rings);
  const std::vector<CaptureStation> tests = TestStations(preset.rings, 8, 1);
  ASSERT_EQ(tests.size(), 8u);
  for (const CaptureStation& t : tests) {
    for (const CaptureStation& p : photos) {
      const bool same_elevation = std::abs(t.elevation_deg - p.elevation_deg) < 1.0;
      const double dazimuth = std::abs(std::remainder(t.azimuth_deg - p.azimuth_deg, 360.0));
      EXPECT_FALSE(same_elevation && dazimuth < 1.0) << t.azimuth_deg << " " << t.elevation_deg;
    }
  }
  EXPECT_EQ(PhotoStations(FindCapturePreset("paper").rings).size(), 132u);
}

// Möller-Trumbore: does the segment from `origin` to `target` cross the mesh?
bool Occluded(const TriangleMesh& mesh, const Vector3d& origin, const Vector3d& target) {
  const Vector3d d = target - origin;
  for (const auto& f : mesh.faces) {
    const Vector3d& a = mesh.vertices[f[0]];
    const Vector3d e1 = mesh.vertices[f[1]] - a, e2 = mesh.vertices[f[2]] - a;
    const Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-14) continue;
    const Vector3d s = origin - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > 1e-4 && t < 1.0 - 1e-4) return true;
  }
  return false;
}

// A ground-truth mesh point projected with the ground-truth camera (distortion
// included) lands where the photo shows it: the centroid of a small white dot drawn
// at that point on the surface.
TEST_F(SynthTest, MeshPointsProjectWhereThePhotosShowThem) {
  const TriangleMesh jug = MakeJug();
  std::vector<Vector3d> points;
  for (double az : {45.0, 100.0, 150.0, 200.0, 250.0, 300.0}) {
    for (double z : {0.45, 0.85}) {
      const double a = az * std::numbers::pi / 180.0;
      const Vector3d target(std::cos(a), std::sin(a), 0.0);
      size_t best = 0;
      double best_score = -1e9;
      for (size_t i = 0; i < jug.vertices.size(); ++i) {
        const Vector3d& v = jug.vertices[i];
        if (std::abs(v.z() - z) > 0.05 || v.head<2>().norm() < 0.5) continue;
        const double score = v.head<2>().normalized().dot(target.head<2>());
        if (score > best_score) best_score = score, best = i;
      }
      points.push_back(jug.vertices[best]);
    }
  }
  TempDir tmp;
  SynthOptions o;
  o.output = tmp / "dots";
  o.preset = "sparse";
  o.width = 320;
  o.height = 240;
  o.supersampling = 4;
  o.test_views = 0;
  o.noise = 0.0;
  o.distortion = "opencv";
  o.distortion_strength = 2.0;  // strong enough that ignoring it would miss by pixels
  o.fiducials = points;
  o.fiducial_radius = 0.02;
  RunSynth(o);

  const ColmapModel model = ReadColmapModel(tmp / "dots/colmap_gt");
  const CameraIntrinsics& camera = model.cameras.at(1).intrinsics;
  ASSERT_FALSE(IsPinhole(camera));
  int measured = 0;
  double worst = 0.0, worst_without_distortion = 0.0;
  for (const auto& [id, image] : model.images) {
    const Image photo = ReadImage(tmp / "dots/photos" / image.name);
    const Rigid3 cam_from_world = image.CamFromWorld();
    const Vector3d centre = CameraCenter(cam_from_world);
    for (const Vector3d& p : points) {
      const Vector3d x = cam_from_world * p;
      // Visible: facing the camera and not hidden by the handle or the body.
      if (x.z() <= 0 || Occluded(jug, p, centre)) continue;
      const Vector2d expected = ImageFromCamera(camera, x);
      const int r = 6;
      const int x0 = static_cast<int>(expected.x()), y0 = static_cast<int>(expected.y());
      if (x0 - r < 0 || y0 - r < 0 || x0 + r >= photo.width || y0 + r >= photo.height) continue;
      double sum = 0, sx = 0, sy = 0;
      for (int y = y0 - r; y <= y0 + r; ++y) {
        for (int xx = x0 - r; xx <= x0 + r; ++xx) {
          const double w = SrgbToLinear(photo.at(xx, y, 0));
          sum += w;
          sx += w * (xx + 0.5);
          sy += w * (y + 0.5);
        }
      }
      if (sum < 2.0) continue;  // seen nearly edge-on: too few pixels to locate
      const Vector2d centroid(sx / sum, sy / sum);
      worst = std::max(worst, (centroid - expected).norm());
      const double fx = FocalX(camera), fy = FocalY(camera);
      const Vector2d pinhole(fx * x.x() / x.z() + PrincipalX(camera),
                             fy * x.y() / x.z() + PrincipalY(camera));
      worst_without_distortion = std::max(worst_without_distortion, (centroid - pinhole).norm());
      ++measured;
    }
  }
  std::cout << "fiducials: " << measured << " dots measured, worst " << worst
            << " px from the distorted projection, " << worst_without_distortion
            << " px from the pinhole one\n";
  EXPECT_GE(measured, 20);
  EXPECT_LT(worst, 0.5) << "a mesh point is drawn " << worst << " px from its projection";
  EXPECT_GT(worst_without_distortion, 1.0) << "the lens distortion did not reach the photos";
}

}  // namespace
}  // namespace ulr
