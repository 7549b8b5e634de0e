#include "render/lumigraph/surface_maps.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/context/headless_context.h"
#include "tests/uv_sphere.h"

namespace ulr {
namespace {

// A sphere seen from an off-centre camera: every covered pixel's point lies on the sphere
// (within its faceting) and projects back to that pixel's centre; the pixels whose rays
// clear the sphere by a margin are not covered, those that meet it well inside are.
TEST(SurfaceMaps, EachPixelHoldsTheNearestPointOfTheProxyOnItsRay) {
  HeadlessContext context;
  const Eigen::Vector3d centre(100.0, -50.0, 20.0);  // far from the origin: the renderer re-centres
  const double radius = 1.0;
  const TriangleMesh sphere = testkit::UvSphere(centre, radius, 48, 96);
  SceneFrame scene;
  scene.center = centre;
  scene.radius = radius;
  SurfaceMapRenderer renderer(sphere, scene);
  const PinholeCamera camera{96, 72, 80.0, 80.0, 50.0, 35.0};
  Rigid3 cam_from_local;
  cam_from_local.translation = -(cam_from_local.rotation * (centre + Eigen::Vector3d(0.3, 0.2, -4.0)));
  const SurfaceMap map = renderer.Render(camera, cam_from_local);
  ASSERT_EQ(map.width, camera.width);
  ASSERT_EQ(map.height, camera.height);
  const Eigen::Vector3d eye = CameraCenter(cam_from_local);
  int covered = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      // The ray through the pixel's centre and its distance from the sphere's centre.
      const Eigen::Vector3d ray = cam_from_local.rotation.transpose() *
                                  Eigen::Vector3d((x + 0.5 - camera.cx) / camera.fx, (y + 0.5 - camera.cy) / camera.fy, 1.0)
                                      .normalized();
      const double miss = (centre - eye - ray.dot(centre - eye) * ray).norm();
      if (miss > 1.02 * radius) {
        EXPECT_FALSE(map.Covered(x, y)) << x << ", " << y;
      }
      if (miss < 0.95 * radius) {
        EXPECT_TRUE(map.Covered(x, y)) << x << ", " << y;
      }
      if (!map.Covered(x, y)) continue;
      ++covered;
      const size_t i = static_cast<size_t>(y) * map.width + x;
      const Eigen::Vector3d point = map.position[i].head<3>().cast<double>() + renderer.origin();
      EXPECT_NEAR((point - centre).norm(), radius, 2e-3 * radius);
      const Eigen::Vector2d pixel = camera.Project(cam_from_local * point);
      EXPECT_NEAR(pixel.x(), x + 0.5, 1e-3);
      EXPECT_NEAR(pixel.y(), y + 0.5, 1e-3);
      // The near side: the normal faces the camera.
      EXPECT_GT(map.normal[i].head<3>().cast<double>().dot(eye - point), 0.0);
    }
  }
  EXPECT_GT(covered, 500);
}

}  // namespace
}  // namespace ulr
