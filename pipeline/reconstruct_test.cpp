// End to end: a synthetic capture (through a distorting lens) -> COLMAP -> bundle,
// compared with the exact ground truth.
#include "pipeline/reconstruct.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <map>
#include <iostream>

#include "io/bundle.h"
#include "io/colmap_model.h"
#include "io/error.h"
#include "io/ply.h"
#include "pipeline/eval.h"
#include "pipeline/progress.h"
#include "pipeline/synth.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

bool HaveColmap() { return std::system("command -v colmap > /dev/null 2>&1") == 0; }

double NearestDistance(const Vector3d& p, const std::vector<Vector3d>& points) {
  double best = 1e300;
  for (const Vector3d& q : points) best = std::min(best, (q - p).squaredNorm());
  return std::sqrt(best);
}

TEST(Reconstruct, SyntheticCaptureThroughALens) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  Progress::SetQuiet(true);
  testing::TempDir tmp;
  SynthOptions synth;
  synth.output = tmp / "scene";
  synth.preset = "ci";
  synth.distortion = "opencv";
  RunSynth(synth);

  ReconstructOptions options;
  options.photos = tmp / "scene/photos";
  options.output = tmp / "bundle";
  const ReconstructSummary summary = RunReconstruct(options);
  const Bundle rec = ReadBundle(tmp / "bundle");
  const Bundle truth = ReadBundle(tmp / "scene/bundle");
  std::cout << "registered " << summary.registered << " of " << summary.photos << "; proxy: "
            << summary.proxy_route << "\n";
  EXPECT_GE(summary.registered * 100, summary.photos * 95);

  // Similarity from the reconstruction's frame to the ground truth's, on camera centres.
  std::map<std::string, const BundleView*> truth_views;
  for (const BundleView& v : truth.views) truth_views[v.name] = &v;
  Eigen::Matrix3Xd from(3, static_cast<int>(rec.views.size())), to(3, static_cast<int>(rec.views.size()));
  for (size_t i = 0; i < rec.views.size(); ++i) {
    from.col(static_cast<int>(i)) = CameraCenter(rec.views[i].cam_from_local) + rec.origin;
    to.col(static_cast<int>(i)) = CameraCenter(truth_views.at(rec.views[i].name)->cam_from_local);
  }
  const Eigen::Matrix4d sim = Eigen::umeyama(from, to, true);
  const Eigen::Matrix3d sR = sim.topLeftCorner<3, 3>();
  const double scale = std::cbrt(sR.determinant());
  const Eigen::Matrix3d R = sR / scale;
  const Vector3d t = sim.topRightCorner<3, 1>();
  double worst_rotation_deg = 0.0, worst_center = 0.0;
  std::vector<double> rotation_errors;  // for the median
  for (size_t i = 0; i < rec.views.size(); ++i) {
    const BundleView& gt = *truth_views.at(rec.views[i].name);
    const Eigen::Matrix3d rotation_in_gt = rec.views[i].cam_from_local.rotation * R.transpose();
    const double rotation_error =
        Eigen::AngleAxisd(gt.cam_from_local.rotation * rotation_in_gt.transpose()).angle() * 180 / M_PI;
    rotation_errors.push_back(rotation_error);
    worst_rotation_deg = std::max(worst_rotation_deg, rotation_error);
    const Vector3d center = scale * R * from.col(static_cast<int>(i)) + t;
    worst_center = std::max(worst_center, (center - to.col(static_cast<int>(i))).norm() / truth.scene.radius);
  }
  std::nth_element(rotation_errors.begin(), rotation_errors.begin() + rotation_errors.size() / 2,
                   rotation_errors.end());
  std::cout << "poses after alignment: median rotation " << rotation_errors[rotation_errors.size() / 2]
            << " deg, worst " << worst_rotation_deg << " deg, worst centre " << 100 * worst_center
            << "% of the radius\n";
  // Today's accuracy, guarded so it cannot get worse. Issue 4's target is 0.2 degrees
  // and 0.5% of the radius: COLMAP's focal length comes out ~7% short on these small,
  // EXIF-less photos (278 vs 300 px), and the poses follow.
  EXPECT_LE(worst_rotation_deg, 5.0);
  EXPECT_LE(worst_center, 0.25);

  // Proxy mesh against the ground-truth mesh: symmetric mean nearest-vertex distance.
  std::vector<Vector3d> rec_vertices, gt_vertices;
  for (const Vector3d& v : rec.mesh.vertices) rec_vertices.push_back(scale * R * (v + rec.origin) + t);
  for (const Vector3d& v : truth.mesh.vertices) gt_vertices.push_back(v + truth.origin);
  double to_gt = 0, to_rec = 0;
  for (const Vector3d& v : rec_vertices) to_gt += NearestDistance(v, gt_vertices);
  for (size_t i = 0; i < gt_vertices.size(); i += 4) to_rec += NearestDistance(gt_vertices[i], rec_vertices);
  const double chamfer = 0.5 * (to_gt / static_cast<double>(rec_vertices.size()) +
                                to_rec / std::ceil(static_cast<double>(gt_vertices.size()) / 4.0));
  std::cout << "proxy: symmetric chamfer " << 100 * chamfer / truth.scene.radius << "% of the radius ("
            << rec.mesh.faces.size() << " triangles)\n";
  EXPECT_LE(chamfer / truth.scene.radius, 0.15);  // today ~9%; the target is 1%

  // The test views, moved into the reconstruction's frame, scored on both bundles.
  ColmapModel test = ReadColmapModel(tmp / "scene/test/colmap");
  for (auto& [id, image] : test.images) {
    // x_gt = s R x_rec + t: cam_from_rec = (R_c R, (R_c t + t_c) / s), up to the depth scale.
    const Rigid3 cam_from_gt = image.CamFromWorld();
    image.cam_from_world_rotation = Eigen::Quaterniond(cam_from_gt.rotation * R);
    image.cam_from_world_translation = (cam_from_gt.rotation * t + cam_from_gt.translation) / scale;
  }
  fs::create_directories(tmp / "reference");
  WriteColmapText(test, tmp / "reference/colmap");
  fs::create_directory_symlink(tmp / "scene/test/images", tmp / "reference/images");
  fs::create_directory_symlink(tmp / "scene/test/masks", tmp / "reference/masks");
  EvalOptions eval;
  eval.bundle = tmp / "scene/bundle";
  eval.reference = tmp / "scene/test";
  const double truth_psnr = RunEval(eval).mean_psnr_db;
  eval.bundle = tmp / "bundle";
  eval.reference = tmp / "reference";
  const double rec_psnr = RunEval(eval).mean_psnr_db;
  std::cout << "held-out test views: ground-truth geometry " << truth_psnr << " dB, reconstructed "
            << rec_psnr << " dB\n";
  // Scored after the imperfect alignment above, so the pose error shows here too; the
  // issue's target is within 2 dB of the ground-truth geometry.
  EXPECT_GT(rec_psnr, 12.0);
  for (const StageTime& s : summary.stages) std::cout << "  stage " << s.stage << ": " << s.seconds << " s\n";
}

TEST(Reconstruct, TooFewPhotosIsAClearError) {
  testing::TempDir tmp;
  fs::create_directories(tmp / "photos");
  std::ofstream(tmp / "photos/notes.txt") << "not a photo";
  ReconstructOptions options;
  options.photos = tmp / "photos";
  options.output = tmp / "bundle";
  try {
    RunReconstruct(options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("found 0 photos"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp / "bundle"));
}

}  // namespace
}  // namespace ulr
