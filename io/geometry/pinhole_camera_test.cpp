#include "io/geometry/pinhole_camera.h"

#include <gtest/gtest.h>

namespace ulr {
namespace {

// A scaled camera sees the same rays: a point lands at the scaled pixel position, and the
// image's corners stay its corners (sizes rounded, so up to the rounding of the size).
TEST(PinholeCamera, AScaledCameraSeesTheSameView) {
  const PinholeCamera camera{1023, 767, 901.5, 899.0, 511.2, 383.9};
  for (const double scale : {0.5, 0.125, 0.33}) {
    const PinholeCamera s = ScaledCamera(camera, scale, 16);
    const double sx = static_cast<double>(s.width) / camera.width, sy = static_cast<double>(s.height) / camera.height;
    EXPECT_NEAR(sx, scale, 1.0 / camera.width);
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.1, -0.2, 1.0), Eigen::Vector3d(-0.4, 0.3, 2.5)}) {
      const Eigen::Vector2d p = camera.Project(x), q = s.Project(x);
      EXPECT_NEAR(q.x(), p.x() * sx, 1e-9);
      EXPECT_NEAR(q.y(), p.y() * sy, 1e-9);
    }
  }
  const PinholeCamera unchanged = ScaledCamera(camera, 1.0);
  EXPECT_EQ(unchanged.width, camera.width);
  EXPECT_EQ(unchanged.fx, camera.fx);
  EXPECT_EQ(ScaledCamera(camera, 1e-6, 16).width, 16);  // never below the floor
}

}  // namespace
}  // namespace ulr
