#include "pipeline/eval/depth_agreement.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/uv_sphere.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

// A camera 4 radii below a unit sphere, looking up at its south pole.
struct Shot {
  PinholeCamera camera{160, 120, 200.0, 200.0, 80.0, 60.0};
  Rigid3 cam_from_world;
  // The camera's axes are the world's (z forward, up the world's z): t = -R C.
  Shot() { cam_from_world.translation = Vector3d(0, 0, 4); }
};

Image SphereMask(const Shot& shot, const MeshRayCaster& sphere) {
  Image mask(shot.camera.width, shot.camera.height, 1);
  const Rigid3 world_from_cam = Inverse(shot.cam_from_world);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      const Vector3d d = (world_from_cam.rotation * shot.camera.Unproject({x + 0.5, y + 0.5})).normalized();
      mask.at(x, y, 0) = std::isfinite(sphere.FirstHit(world_from_cam.translation, d).distance) ? 1.0f : 0.0f;
    }
  return mask;
}

TEST(DepthAgreement, AHoleThatShowsTheFarWallIsWrongThoughCovered) {
  const TriangleMesh truth = testkit::UvSphere(Vector3d::Zero(), 1.0, 48, 96);
  // The same sphere with its lowest 8 rings gone: from below, the hole shows the inside
  // of the far (upper) wall, so every pixel of the mask is still covered.
  TriangleMesh holed = truth;
  holed.faces.clear();
  for (const auto& f : truth.faces) {
    bool low = true;
    for (const uint32_t v : f) low = low && truth.vertices[v].z() < -std::cos(std::acos(-1.0) * 8 / 48) + 1e-9;
    if (!low) holed.faces.push_back(f);
  }
  ASSERT_LT(holed.faces.size(), truth.faces.size());
  const MeshRayCaster truth_rays(truth), holed_rays(holed);
  const Shot shot;
  const Image mask = SphereMask(shot, truth_rays);
  DepthAgreementOptions options;
  options.tolerance = 0.01;
  const DepthAgreement same = MeasureDepthAgreement(truth_rays, truth_rays, shot.camera, shot.cam_from_world, mask, options);
  ASSERT_GT(same.scored, 3000u);
  EXPECT_EQ(same.wrong, 0u);
  const DepthAgreement hole = MeasureDepthAgreement(holed_rays, truth_rays, shot.camera, shot.cam_from_world, mask, options);
  EXPECT_EQ(hole.missing, 0u) << "the far wall covers the hole";
  // The hole's rim (radius sin 30 deg = 0.5, 4 - cos 30 deg = 3.13 from the camera)
  // against the sphere's outline (tangent 1 / sqrt(15)): (0.5 / 3.13 * sqrt(15))^2 = 38%
  // of the disc, a little more of the mask less its edge.
  EXPECT_GT(hole.WrongShare(), 0.35);
  EXPECT_LT(hole.WrongShare(), 0.45);
}

TEST(DepthAgreement, ToleranceAndMissingProxy) {
  const TriangleMesh truth = testkit::UvSphere(Vector3d::Zero(), 1.0, 48, 96);
  const MeshRayCaster truth_rays(truth);
  const Shot shot;
  const Image mask = SphereMask(shot, truth_rays);
  TriangleMesh scaled = truth;
  for (Vector3d& v : scaled.vertices) v *= 1.005;
  DepthAgreementOptions options;
  options.tolerance = 0.01;
  EXPECT_EQ(MeasureDepthAgreement(MeshRayCaster(scaled), truth_rays, shot.camera, shot.cam_from_world, mask, options).wrong, 0u);
  for (Vector3d& v : scaled.vertices) v *= 1.03 / 1.005;
  const DepthAgreement far = MeasureDepthAgreement(MeshRayCaster(scaled), truth_rays, shot.camera, shot.cam_from_world, mask, options);
  EXPECT_GT(far.WrongShare(), 0.95);
  const DepthAgreement none = MeasureDepthAgreement(MeshRayCaster(TriangleMesh{}), truth_rays, shot.camera, shot.cam_from_world, mask, options);
  EXPECT_EQ(none.missing, none.scored);
  EXPECT_DOUBLE_EQ(none.WrongShare(), 1.0);
  // A mask of the wrong size, and a tolerance that is not positive, are refused.
  EXPECT_THROW(MeasureDepthAgreement(truth_rays, truth_rays, shot.camera, shot.cam_from_world, Image(10, 10, 1), options), Error);
  options.tolerance = 0;
  EXPECT_THROW(options.Check(), Error);
}

}  // namespace
}  // namespace ulr
