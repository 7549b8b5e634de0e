#include "io/geometry/camera_model.h"

#include <chrono>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "io/core/error.h"

namespace ulr {
namespace {

// Realistic parameters for a 640 x 480 sensor: moderate distortion for the
// perspective models, a ~150 degree diagonal for the fisheye ones. Every model
// stays monotonic over the whole image, so each pixel has exactly one ray.
CameraIntrinsics RealisticCamera(CameraModelId model) {
  CameraIntrinsics camera;
  camera.model = model;
  camera.width = 640;
  camera.height = 480;
  switch (model) {
    case CameraModelId::kSimplePinhole:
      camera.params = {500.0, 320.0, 240.0};
      break;
    case CameraModelId::kPinhole:
      camera.params = {510.0, 505.0, 321.5, 239.25};
      break;
    case CameraModelId::kSimpleRadial:
      camera.params = {500.0, 320.0, 240.0, -0.08};
      break;
    case CameraModelId::kRadial:
      camera.params = {500.0, 320.0, 240.0, -0.1, 0.02};
      break;
    case CameraModelId::kOpenCV:
      camera.params = {510.0, 505.0, 321.0, 239.0, -0.12, 0.03, 0.001, -0.0015};
      break;
    case CameraModelId::kOpenCVFisheye:
      camera.params = {300.0, 301.0, 320.0, 240.0, 0.05, -0.01, 0.002, -0.0005};
      break;
    case CameraModelId::kFullOpenCV:
      camera.params = {510.0, 505.0, 321.0, 239.0, -0.2, 0.05, 0.001, -0.001,
                       0.01,  -0.1,  0.02,  0.005};
      break;
    case CameraModelId::kFOV:
      camera.params = {400.0, 402.0, 320.0, 240.0, 0.9};
      break;
    case CameraModelId::kSimpleRadialFisheye:
      camera.params = {300.0, 320.0, 240.0, 0.03};
      break;
    case CameraModelId::kRadialFisheye:
      camera.params = {300.0, 320.0, 240.0, 0.03, -0.005};
      break;
    case CameraModelId::kThinPrismFisheye:
      camera.params = {300.0,  301.0, 320.0,  240.0,   0.03,  -0.005,
                       0.001, -0.001, 0.0005, -0.0001, 0.001, -0.0008};
      break;
  }
  return camera;
}

// Pixels on a grid covering the image, borders included.
std::vector<Eigen::Vector2d> PixelGrid(const CameraIntrinsics& camera, int steps) {
  std::vector<Eigen::Vector2d> pixels;
  for (int j = 0; j <= steps; ++j) {
    for (int i = 0; i <= steps; ++i) {
      pixels.emplace_back(camera.width * i / static_cast<double>(steps),
                          camera.height * j / static_cast<double>(steps));
    }
  }
  return pixels;
}

Eigen::Vector2d NormalizedFromPixel(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel) {
  return {(pixel.x() - PrincipalX(camera)) / FocalX(camera),
          (pixel.y() - PrincipalY(camera)) / FocalY(camera)};
}

TEST(CameraModel, NamesIdsAndParamCounts) {
  const std::vector<std::pair<std::string, int>> expected = {
      {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4},         {"SIMPLE_RADIAL", 4},
      {"RADIAL", 5},         {"OPENCV", 8},          {"OPENCV_FISHEYE", 8},
      {"FULL_OPENCV", 12},   {"FOV", 5},             {"SIMPLE_RADIAL_FISHEYE", 4},
      {"RADIAL_FISHEYE", 5}, {"THIN_PRISM_FISHEYE", 12}};
  const std::vector<CameraModelId> models = AllCameraModels();
  ASSERT_EQ(models.size(), expected.size());
  for (size_t i = 0; i < models.size(); ++i) {
    EXPECT_EQ(static_cast<int>(models[i]), static_cast<int>(i));
    EXPECT_EQ(CameraModelName(models[i]), expected[i].first);
    EXPECT_EQ(CameraModelNumParams(models[i]), expected[i].second);
    EXPECT_EQ(CameraModelFromName(expected[i].first), models[i]);
    EXPECT_EQ(CameraModelFromInt(static_cast<int>(i)), models[i]);
    EXPECT_EQ(static_cast<int>(RealisticCamera(models[i]).params.size()), expected[i].second);
  }
  EXPECT_FALSE(CameraModelFromName("simple_radial").has_value());  // COLMAP is case-sensitive
  EXPECT_FALSE(CameraModelFromName("").has_value());
  EXPECT_FALSE(CameraModelFromInt(-1).has_value());
  EXPECT_FALSE(CameraModelFromInt(11).has_value());
}

TEST(CameraModel, FocalAndPrincipalPointAccessors) {
  const CameraIntrinsics simple = RealisticCamera(CameraModelId::kSimpleRadial);
  EXPECT_EQ(FocalX(simple), 500.0);
  EXPECT_EQ(FocalY(simple), 500.0);
  EXPECT_EQ(PrincipalX(simple), 320.0);
  EXPECT_EQ(PrincipalY(simple), 240.0);
  const CameraIntrinsics opencv = RealisticCamera(CameraModelId::kOpenCV);
  EXPECT_EQ(FocalX(opencv), 510.0);
  EXPECT_EQ(FocalY(opencv), 505.0);
  EXPECT_EQ(PrincipalX(opencv), 321.0);
  EXPECT_EQ(PrincipalY(opencv), 239.0);
  const CameraIntrinsics fov = RealisticCamera(CameraModelId::kFOV);
  EXPECT_EQ(FocalY(fov), 402.0);
  EXPECT_EQ(PrincipalY(fov), 240.0);
}

TEST(CameraModel, PinholeIsIdentity) {
  for (const CameraModelId model : AllCameraModels()) {
    const CameraIntrinsics camera = RealisticCamera(model);
    const bool pinhole = model == CameraModelId::kSimplePinhole || model == CameraModelId::kPinhole;
    EXPECT_EQ(IsPinhole(camera), pinhole) << CameraModelName(model);
  }
  const CameraIntrinsics camera = RealisticCamera(CameraModelId::kPinhole);
  const Eigen::Vector2d xy(0.37, -0.21);
  EXPECT_EQ(DistortNormalized(camera, xy), xy);
  EXPECT_EQ(UndistortNormalized(camera, xy), xy);
  const Eigen::Vector3d x_in_cam(0.9, -0.4, 2.5);
  const Eigen::Vector2d pixel = ImageFromCamera(camera, x_in_cam);
  EXPECT_DOUBLE_EQ(pixel.x(), 510.0 * 0.9 / 2.5 + 321.5);
  EXPECT_DOUBLE_EQ(pixel.y(), 505.0 * -0.4 / 2.5 + 239.25);
  // The principal point is where the optical axis lands: no half-pixel shift.
  EXPECT_EQ(ImageFromCamera(camera, Eigen::Vector3d(0, 0, 1)), Eigen::Vector2d(321.5, 239.25));
}

TEST(CameraModel, OpticalAxisMapsToPrincipalPointForEveryModel) {
  for (const CameraModelId model : AllCameraModels()) {
    const CameraIntrinsics camera = RealisticCamera(model);
    EXPECT_EQ(DistortNormalized(camera, Eigen::Vector2d::Zero()), Eigen::Vector2d::Zero())
        << CameraModelName(model);
    EXPECT_EQ(UndistortNormalized(camera, Eigen::Vector2d::Zero()), Eigen::Vector2d::Zero())
        << CameraModelName(model);
    EXPECT_EQ(ImageFromCamera(camera, Eigen::Vector3d(0, 0, 3)),
              Eigen::Vector2d(PrincipalX(camera), PrincipalY(camera)))
        << CameraModelName(model);
  }
}

TEST(CameraModel, DistortUndistortRoundTripOverTheImage) {
  for (const CameraModelId model : AllCameraModels()) {
    const CameraIntrinsics camera = RealisticCamera(model);
    double worst_forward = 0.0;
    double worst_backward = 0.0;
    for (const Eigen::Vector2d& pixel : PixelGrid(camera, 24)) {
      const Eigen::Vector2d distorted = NormalizedFromPixel(camera, pixel);
      const Eigen::Vector2d ideal = UndistortNormalized(camera, distorted);
      worst_forward =
          std::max(worst_forward, (DistortNormalized(camera, ideal) - distorted).norm());
      // And the other way round, starting from the ideal point.
      const Eigen::Vector2d again = UndistortNormalized(camera, DistortNormalized(camera, ideal));
      worst_backward = std::max(worst_backward, (again - ideal).norm() / (1.0 + ideal.norm()));
    }
    EXPECT_LT(worst_forward, 1e-9) << CameraModelName(model);
    EXPECT_LT(worst_backward, 1e-9) << CameraModelName(model);
  }
}

TEST(CameraModel, ImageFromCameraInvertsCameraFromImage) {
  for (const CameraModelId model : AllCameraModels()) {
    const CameraIntrinsics camera = RealisticCamera(model);
    double worst = 0.0;
    for (const Eigen::Vector2d& pixel : PixelGrid(camera, 24)) {
      const Eigen::Vector2d ray = CameraFromImage(camera, pixel);
      // Any point along the ray projects to the same pixel.
      const Eigen::Vector3d x_in_cam = 3.7 * Eigen::Vector3d(ray.x(), ray.y(), 1.0);
      worst = std::max(worst, (ImageFromCamera(camera, x_in_cam) - pixel).norm());
    }
    EXPECT_LT(worst, 1e-6) << CameraModelName(model);
  }
}

TEST(CameraModel, DistortionActuallyMovesPoints) {
  // Guards the round-trip tests against a DistortNormalized that became identity.
  for (const CameraModelId model : AllCameraModels()) {
    const CameraIntrinsics camera = RealisticCamera(model);
    if (IsPinhole(camera)) continue;
    // Not r = 0.5: there the FOV model maps every point to itself.
    const Eigen::Vector2d xy(0.6, 0.45);
    EXPECT_GT((DistortNormalized(camera, xy) - xy).norm(), 1e-3) << CameraModelName(model);
  }
}

// The following compare with the formulas written out independently (OpenCV
// documentation form), for one point each.

TEST(CameraModel, SimpleRadialMatchesHandFormula) {
  const CameraIntrinsics camera = RealisticCamera(CameraModelId::kSimpleRadial);
  const Eigen::Vector3d x_in_cam(0.3, -0.2, 2.0);
  // u = 0.15, v = -0.1, r^2 = 0.0325, 1 + k r^2 = 1 - 0.08 * 0.0325 = 0.9974
  const double scale = 0.9974;
  const Eigen::Vector2d pixel = ImageFromCamera(camera, x_in_cam);
  EXPECT_NEAR(pixel.x(), 500.0 * 0.15 * scale + 320.0, 1e-10);
  EXPECT_NEAR(pixel.y(), 500.0 * -0.1 * scale + 240.0, 1e-10);
}

TEST(CameraModel, OpenCVMatchesHandFormula) {
  const CameraIntrinsics camera = RealisticCamera(CameraModelId::kOpenCV);
  const double k1 = -0.12, k2 = 0.03, p1 = 0.001, p2 = -0.0015;
  const Eigen::Vector3d x_in_cam(1.0, 0.5, 2.5);
  const double x = 0.4, y = 0.2;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  const Eigen::Vector2d pixel = ImageFromCamera(camera, x_in_cam);
  EXPECT_NEAR(pixel.x(), 510.0 * xd + 321.0, 1e-10);
  EXPECT_NEAR(pixel.y(), 505.0 * yd + 239.0, 1e-10);
  // And by literal numbers, in case both sides share a misconception:
  // r2 = 0.2, radial = 1 - 0.024 + 0.0012 = 0.9772,
  // xd = 0.39088 + 0.00016 - 0.0015 * 0.52 = 0.39026, yd = 0.19544 + 0.00028 - 0.00024 = 0.19548.
  EXPECT_NEAR(pixel.x(), 510.0 * 0.39026 + 321.0, 1e-9);
  EXPECT_NEAR(pixel.y(), 505.0 * 0.19548 + 239.0, 1e-9);
}

TEST(CameraModel, OpenCVFisheyeMatchesHandFormula) {
  const CameraIntrinsics camera = RealisticCamera(CameraModelId::kOpenCVFisheye);
  const Eigen::Vector3d x_in_cam(1.2, -0.9, 1.0);  // r = 1.5: well off axis
  const double r = 1.5;
  const double theta = std::atan(r);
  const double t2 = theta * theta;
  const double theta_d =
      theta * (1 + 0.05 * t2 - 0.01 * t2 * t2 + 0.002 * std::pow(t2, 3) - 0.0005 * std::pow(t2, 4));
  const Eigen::Vector2d pixel = ImageFromCamera(camera, x_in_cam);
  EXPECT_NEAR(pixel.x(), 300.0 * theta_d / r * 1.2 + 320.0, 1e-9);
  EXPECT_NEAR(pixel.y(), 301.0 * theta_d / r * -0.9 + 240.0, 1e-9);
}

TEST(CameraModel, FovMatchesHandFormula) {
  const CameraIntrinsics camera = RealisticCamera(CameraModelId::kFOV);
  const double omega = 0.9;
  // r = 0.75 (at r = 0.5 the FOV map is the identity for every omega).
  const Eigen::Vector3d x_in_cam(0.9, 1.2, 2.0);
  const double r = 0.75;
  const double r_d = std::atan(2.0 * r * std::tan(omega / 2.0)) / omega;
  const Eigen::Vector2d pixel = ImageFromCamera(camera, x_in_cam);
  EXPECT_NEAR(pixel.x(), 400.0 * r_d / r * 0.45 + 320.0, 1e-9);
  EXPECT_NEAR(pixel.y(), 402.0 * r_d / r * 0.6 + 240.0, 1e-9);
  EXPECT_GT(std::abs(r_d - r), 0.01);  // the check above is not vacuous
}

TEST(CameraModel, ThinPrismFisheyeMatchesHandFormula) {
  const CameraIntrinsics camera = RealisticCamera(CameraModelId::kThinPrismFisheye);
  const Eigen::Vector3d x_in_cam(0.5, 0.25, 1.0);
  // Equidistant first, then the polynomial terms on (theta/r) * (u, v).
  const double r = std::hypot(0.5, 0.25);
  const double theta = std::atan(r);
  const double u = 0.5 * theta / r, v = 0.25 * theta / r;
  const double r2 = u * u + v * v;
  const double radial = 0.03 * r2 - 0.005 * r2 * r2 + 0.0005 * std::pow(r2, 3) -
                        0.0001 * std::pow(r2, 4);
  const double ud = u + u * radial + 2 * 0.001 * u * v - 0.001 * (r2 + 2 * u * u) + 0.001 * r2;
  const double vd = v + v * radial + 2 * -0.001 * u * v + 0.001 * (r2 + 2 * v * v) - 0.0008 * r2;
  const Eigen::Vector2d pixel = ImageFromCamera(camera, x_in_cam);
  EXPECT_NEAR(pixel.x(), 300.0 * ud + 320.0, 1e-9);
  EXPECT_NEAR(pixel.y(), 301.0 * vd + 240.0, 1e-9);
}

TEST(CameraModel, FovSmallOmegaReproducesColmapTaylorBranch) {
  // COLMAP 3.8 uses 1 + w^2 r^2 / 3 - w^2 / 12 for w^2 < 1e-4 (the expansion of
  // its inverse); matching COLMAP means matching that, not the closed form.
  CameraIntrinsics camera = RealisticCamera(CameraModelId::kFOV);
  const double omega = 0.005;
  camera.params[4] = omega;
  // r^2 = 0.5625; not r = 0.5, where r^2/3 - 1/12 vanishes and both signs agree.
  const Eigen::Vector2d xy(0.6, 0.45);
  const double factor = omega * omega * 0.5625 / 3.0 - omega * omega / 12.0 + 1.0;
  const Eigen::Vector2d distorted = DistortNormalized(camera, xy);
  EXPECT_NEAR(distorted.x(), 0.6 * factor, 1e-16);
  EXPECT_NEAR(distorted.y(), 0.45 * factor, 1e-16);
  EXPECT_GT(std::abs(factor - 1.0), 1e-6);  // distinguishable at this tolerance
  // Still invertible by our Newton.
  EXPECT_LT((UndistortNormalized(camera, distorted) - xy).norm(), 1e-12);
}

TEST(CameraModel, FovUndistortAcrossColmapsTaylorSeam) {
  // COLMAP's r^2 < 1e-4 Taylor branch leaves a tiny jump at r = 0.01; targets in
  // it have no exact preimage. Undistortion must still succeed there.
  CameraIntrinsics camera = RealisticCamera(CameraModelId::kFOV);
  camera.params[4] = 2.0;  // wide lens: the largest jump
  const Eigen::Vector2d direction = Eigen::Vector2d(3.0, 4.0).normalized();
  const double seam = DistortNormalized(camera, 0.01 * direction).norm();
  for (int i = -50; i <= 50; ++i) {
    const Eigen::Vector2d target = (seam + i * 1e-10) * direction;  // the jump is ~3e-9
    Eigen::Vector2d ideal;
    ASSERT_NO_THROW(ideal = UndistortNormalized(camera, target)) << i;
    EXPECT_LT((DistortNormalized(camera, ideal) - target).norm(), 1e-8) << i;
  }
}

TEST(CameraModel, UndistortThrowsWithoutPreimageAndDoesNotHang) {
  // r_d = r (1 - 0.5 r^2) peaks at r_d = 0.544: r_d = 1 is unreachable.
  CameraIntrinsics camera = RealisticCamera(CameraModelId::kSimpleRadial);
  camera.params[3] = -0.5;
  const auto start = std::chrono::steady_clock::now();
  try {
    UndistortNormalized(camera, Eigen::Vector2d(0.6, 0.8));
    FAIL() << "expected ulr::Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("did not converge"), std::string::npos)
        << error.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  EXPECT_THROW(UndistortNormalized(camera, Eigen::Vector2d(std::nan(""), 0.0)), Error);
}

TEST(CameraModel, CheckIntrinsicsAcceptsRealisticCameras) {
  for (const CameraModelId model : AllCameraModels()) {
    EXPECT_NO_THROW(CheckIntrinsics(RealisticCamera(model), "cams.txt", "camera 1"));
  }
}

void ExpectCheckFails(const CameraIntrinsics& camera, const std::string& needle) {
  try {
    CheckIntrinsics(camera, "some/dir/cams.txt", "camera 7");
    ADD_FAILURE() << "expected ulr::Error containing " << needle;
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("some/dir/cams.txt"), std::string::npos) << message;
    EXPECT_NE(message.find("camera 7"), std::string::npos) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
  }
}

TEST(CameraModel, CheckIntrinsicsRejectsBadCameras) {
  CameraIntrinsics camera = RealisticCamera(CameraModelId::kOpenCV);
  camera.params.pop_back();
  ExpectCheckFails(camera, "needs 8 params, got 7");

  camera = RealisticCamera(CameraModelId::kSimplePinhole);
  camera.params.push_back(0.1);
  ExpectCheckFails(camera, "needs 3 params, got 4");

  camera = RealisticCamera(CameraModelId::kPinhole);
  camera.width = 0;
  ExpectCheckFails(camera, "width");

  camera = RealisticCamera(CameraModelId::kPinhole);
  camera.height = -3;
  ExpectCheckFails(camera, "height");

  camera = RealisticCamera(CameraModelId::kRadial);
  camera.params[4] = std::nan("");
  ExpectCheckFails(camera, "params[4] is not finite");

  camera = RealisticCamera(CameraModelId::kFOV);
  camera.params[1] = -400.0;
  ExpectCheckFails(camera, "focal length must be > 0");

  camera = RealisticCamera(CameraModelId::kSimpleRadial);
  camera.params[0] = 0.0;
  ExpectCheckFails(camera, "focal length must be > 0");

  camera = RealisticCamera(CameraModelId::kPinhole);
  camera.model = static_cast<CameraModelId>(42);
  ExpectCheckFails(camera, "unknown camera model id 42");
}

}  // namespace
}  // namespace ulr
