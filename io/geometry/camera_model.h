// COLMAP 3.8 camera models: names, parameter layouts and the projection formulas
// of src/base/camera_models.h, so that pixels computed here agree with COLMAP's
// reprojections to rounding.
//
// Frames and conventions (COLMAP's):
//   - camera frame: x right, y down, z forward;
//   - "normalized" coordinates are the ideal pinhole ones (X/Z, Y/Z);
//   - pixels: the top-left image corner is (0,0), the first pixel centre is
//     (0.5,0.5), the bottom-right corner is (width,height). No 0.5 shifts occur
//     anywhere in this module.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/pinhole_camera.h"

namespace ulr {

// Values are COLMAP's model ids: they are what cameras.bin stores.
enum class CameraModelId : int {
  kSimplePinhole = 0,        // f, cx, cy
  kPinhole = 1,              // fx, fy, cx, cy
  kSimpleRadial = 2,         // f, cx, cy, k
  kRadial = 3,               // f, cx, cy, k1, k2
  kOpenCV = 4,               // fx, fy, cx, cy, k1, k2, p1, p2
  kOpenCVFisheye = 5,        // fx, fy, cx, cy, k1, k2, k3, k4
  kFullOpenCV = 6,           // fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6
  kFOV = 7,                  // fx, fy, cx, cy, omega
  kSimpleRadialFisheye = 8,  // f, cx, cy, k
  kRadialFisheye = 9,        // f, cx, cy, k1, k2
  kThinPrismFisheye = 10,    // fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1
};

// COLMAP's upper-case name, e.g. "SIMPLE_RADIAL" (what cameras.txt stores).
std::string_view CameraModelName(CameraModelId model);
// Exact, case-sensitive match of COLMAP's name; nullopt when unknown.
std::optional<CameraModelId> CameraModelFromName(std::string_view name);
// nullopt for ids outside 0..10.
std::optional<CameraModelId> CameraModelFromInt(int id);
int CameraModelNumParams(CameraModelId model);
// Every model, in id order.
std::vector<CameraModelId> AllCameraModels();

struct CameraIntrinsics {
  CameraModelId model = CameraModelId::kPinhole;
  int width = 0;
  int height = 0;
  // In COLMAP's order for `model` (see the enum).
  std::vector<double> params;
};

// For the one-focal models FocalX == FocalY == f. They read params without
// checking the size: call CheckIntrinsics on anything from outside first.
double FocalX(const CameraIntrinsics& camera);
double FocalY(const CameraIntrinsics& camera);
double PrincipalX(const CameraIntrinsics& camera);
double PrincipalY(const CameraIntrinsics& camera);
// True for the models without distortion terms: SIMPLE_PINHOLE and PINHOLE.
bool IsPinhole(const CameraIntrinsics& camera);
// The camera's pinhole part (size, focal lengths, principal point), its distortion
// dropped; and a pinhole camera as COLMAP's PINHOLE model.
PinholeCamera PinholeOf(const CameraIntrinsics& camera);
CameraIntrinsics AsPinholeIntrinsics(const PinholeCamera& camera);

// Ideal normalized (X/Z, Y/Z) -> distorted normalized coordinates, i.e. what
// COLMAP 3.8's WorldToImage computes before applying focal and principal point.
// The identity for pinhole models.
Eigen::Vector2d DistortNormalized(const CameraIntrinsics& camera, const Eigen::Vector2d& xy);

// The inverse of DistortNormalized, by damped Newton iteration. Converges to a
// residual |Distort(result) - xy_distorted| <= 1e-12 * max(1, |xy_distorted|) for
// realistic lenses; throws ulr::Error when it cannot get within 1e-9 (see the
// .cpp for why there are two tolerances). The identity for pinhole models.
Eigen::Vector2d UndistortNormalized(const CameraIntrinsics& camera,
                                    const Eigen::Vector2d& xy_distorted);

// COLMAP 3.8 WorldToImage of (X/Z, Y/Z): pixel = K * DistortNormalized(X/Z, Y/Z).
// Like COLMAP it does not test Z: callers cull points with Z <= 0 themselves
// (Z < 0 projects through the centre, Z == 0 gives inf/nan).
Eigen::Vector2d ImageFromCamera(const CameraIntrinsics& camera, const Eigen::Vector3d& x_in_cam);

// Pixel -> undistorted normalized (x, y); the viewing ray is (x, y, 1).
Eigen::Vector2d CameraFromImage(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel);

// Throws via ThrowIn(file, field, ...) unless the params size matches the model,
// width and height are > 0, every param is finite and the focal length(s) > 0.
void CheckIntrinsics(const CameraIntrinsics& camera, const std::filesystem::path& file,
                     std::string_view field);

}  // namespace ulr
