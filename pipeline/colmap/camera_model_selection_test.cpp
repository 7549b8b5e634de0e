#include "pipeline/colmap/camera_model_selection.h"

#include <gtest/gtest.h>

#include <random>

#include "io/core/error.h"

namespace ulr {
namespace {

CameraIntrinsics SimpleRadial(double k) {
  return {CameraModelId::kSimpleRadial, 320, 240, {300.0, 160.0, 120.0, k}};
}

TEST(CameraModelSelection, PromotionKeepsEveryProjection) {
  const CameraIntrinsics simple = SimpleRadial(-0.08);
  const CameraIntrinsics opencv = PromoteIntrinsics(simple);
  const CameraIntrinsics full = PromoteIntrinsics(opencv);
  EXPECT_EQ(opencv.model, CameraModelId::kOpenCV);
  EXPECT_EQ(full.model, CameraModelId::kFullOpenCV);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d x(u(rng), u(rng), 1.0);
    const Eigen::Vector2d p = ImageFromCamera(simple, x);
    EXPECT_LT((ImageFromCamera(opencv, x) - p).norm(), 1e-12);
    EXPECT_LT((ImageFromCamera(full, x) - p).norm(), 1e-12);
  }
  EXPECT_THROW(PromoteIntrinsics(full), Error);
}

TEST(CameraModelSelection, UnphysicalIntrinsicsAreNamed) {
  std::string why;
  EXPECT_TRUE(IntrinsicsArePhysical(PromoteIntrinsics(SimpleRadial(-0.08)), &why)) << why;
  CameraIntrinsics off = PromoteIntrinsics(SimpleRadial(-0.08));
  off.params[3] = 136.4;  // cy 16 px (6.8%) below the centre: what weak geometry gave
  EXPECT_FALSE(IntrinsicsArePhysical(off, &why));
  EXPECT_NE(why.find("principal point"), std::string::npos);
  CameraIntrinsics stretched = PromoteIntrinsics(SimpleRadial(0.0));
  stretched.params[1] = 310.0;
  EXPECT_FALSE(IntrinsicsArePhysical(stretched, &why));
  EXPECT_NE(why.find("fx/fy"), std::string::npos);
  // k2 = -0.67 (also seen on weak geometry) folds the image before its corners.
  CameraIntrinsics folding = PromoteIntrinsics(SimpleRadial(0.026));
  folding.params[5] = -0.67;
  EXPECT_FALSE(IntrinsicsArePhysical(folding, &why));
  EXPECT_NE(why.find("folds"), std::string::npos);
}

TEST(CameraModelSelection, ReprojectionRmsMeasuresTheResiduals) {
  ColmapModel model;
  model.cameras[1] = {1, SimpleRadial(0.0)};
  ColmapImage image;
  image.image_id = 1;
  image.camera_id = 1;
  image.name = "a.png";
  ColmapPoint3D point;
  point.point3D_id = 1;
  point.xyz = Eigen::Vector3d(0.1, -0.2, 4.0);
  const Eigen::Vector2d exact = ImageFromCamera(model.cameras[1].intrinsics, point.xyz);
  // Two observations of the point, 3 px and 4 px off: RMS = sqrt((9 + 16) / 2).
  image.points2D = {{exact + Eigen::Vector2d(3, 0), 1}, {exact + Eigen::Vector2d(0, -4), 1}};
  point.track = {{1, 0}, {1, 1}};
  model.images[1] = image;
  model.points3D[1] = point;
  EXPECT_NEAR(ReprojectionRms(model), std::sqrt(12.5), 1e-9);
}

}  // namespace
}  // namespace ulr
