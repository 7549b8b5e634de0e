// Expectations shared by the importer tests: an imported bundle against the ground truth.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "io/bundle/bundle.h"
#include "pipeline/eval/eval.h"

namespace ulr::testkit {

// The same cameras view by view: names, intrinsics and world poses (each bundle is
// re-centred on its own origin) to within `tolerance` (pixels, world units), rotations
// to within `rotation_tolerance` (Frobenius norm of the difference).
inline void ExpectSameCameras(const Bundle& imported, const Bundle& truth, double tolerance,
                              double rotation_tolerance) {
  ASSERT_EQ(imported.views.size(), truth.views.size());
  for (size_t i = 0; i < truth.views.size(); ++i) {
    const BundleView& a = imported.views[i];
    const BundleView& b = truth.views[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_NEAR(a.camera.fx, b.camera.fx, tolerance) << a.name;
    EXPECT_NEAR(a.camera.fy, b.camera.fy, tolerance) << a.name;
    EXPECT_NEAR(a.camera.cx, b.camera.cx, tolerance) << a.name;
    EXPECT_NEAR(a.camera.cy, b.camera.cy, tolerance) << a.name;
    const Eigen::Vector3d world_a = CameraCenter(a.cam_from_local) + imported.origin;
    const Eigen::Vector3d world_b = CameraCenter(b.cam_from_local) + truth.origin;
    EXPECT_LT((world_a - world_b).norm(), tolerance) << a.name;
    EXPECT_LT((a.cam_from_local.rotation - b.cam_from_local.rotation).norm(), rotation_tolerance) << a.name;
  }
}

// The bundle renders the scene's held-out test views (SCENE/test) within `db` of the
// ground-truth bundle (SCENE/bundle), mean PSNR inside the masks.
inline void ExpectHeldOutViewsLikeTheTruth(const std::filesystem::path& bundle, const std::filesystem::path& scene,
                                           double db) {
  EvalOptions eval;
  eval.reference = scene / "test";
  eval.bundle = scene / "bundle";
  const double truth_psnr = RunEval(eval).mean_psnr_db;
  eval.bundle = bundle;
  const double psnr = RunEval(eval).mean_psnr_db;
  std::cout << "test views: ground-truth bundle " << truth_psnr << " dB, " << bundle.filename().string() << " "
            << psnr << " dB\n";
  EXPECT_NEAR(psnr, truth_psnr, db);
}

}  // namespace ulr::testkit
