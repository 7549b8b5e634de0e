#include "io/geometry/camera_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "io/core/error.h"
#include "io/geometry/lens_inverse.h"

namespace ulr {
namespace {

struct ModelInfo {
  CameraModelId id;
  std::string_view name;
  int num_params;
  // 1: params start "f, cx, cy"; 2: params start "fx, fy, cx, cy".
  int num_focals;
};

// Indexed by the model id, so the table doubles as the id -> info lookup.
constexpr std::array<ModelInfo, 11> kModels = {{
    {CameraModelId::kSimplePinhole, "SIMPLE_PINHOLE", 3, 1},
    {CameraModelId::kPinhole, "PINHOLE", 4, 2},
    {CameraModelId::kSimpleRadial, "SIMPLE_RADIAL", 4, 1},
    {CameraModelId::kRadial, "RADIAL", 5, 1},
    {CameraModelId::kOpenCV, "OPENCV", 8, 2},
    {CameraModelId::kOpenCVFisheye, "OPENCV_FISHEYE", 8, 2},
    {CameraModelId::kFullOpenCV, "FULL_OPENCV", 12, 2},
    {CameraModelId::kFOV, "FOV", 5, 2},
    {CameraModelId::kSimpleRadialFisheye, "SIMPLE_RADIAL_FISHEYE", 4, 1},
    {CameraModelId::kRadialFisheye, "RADIAL_FISHEYE", 5, 1},
    {CameraModelId::kThinPrismFisheye, "THIN_PRISM_FISHEYE", 12, 2},
}};

const ModelInfo& Info(CameraModelId model) {
  const int index = static_cast<int>(model);
  if (index < 0 || index >= static_cast<int>(kModels.size())) {
    throw Error(StrCat("camera model id ", index, " does not exist"));
  }
  return kModels[index];
}

// Index of the first distortion parameter (after focal(s) and principal point).
int ExtraBegin(CameraModelId model) { return Info(model).num_focals + 2; }

// The expressions below keep COLMAP 3.8's operation order (e.g. x = u + du rather
// than u * (1 + radial)) so that results agree with COLMAP to the last bit where
// the compiler does not contract or reorder (ISO C++ mode: no FMA contraction).

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// Equidistant fisheye: thetad(theta) is the model's polynomial in theta = atan(r);
// below r = eps COLMAP leaves the point unchanged.
template <typename ThetaD>
Eigen::Vector2d DistortFisheye(double u, double v, ThetaD thetad_of_theta) {
  const double r = std::sqrt(u * u + v * v);
  double du = 0.0;
  double dv = 0.0;
  if (r > kEpsilon) {
    const double theta = std::atan(r);
    const double thetad = thetad_of_theta(theta);
    du = u * thetad / r - u;
    dv = v * thetad / r - v;
  }
  return {u + du, v + dv};
}

// FOV (Devernay-Faugeras): x_d = x * factor with factor = atan(2 r tan(w/2)) / (r w).
// COLMAP switches to Taylor expansions below w^2 < 1e-4 and r^2 < 1e-4; we keep
// both branches verbatim to reproduce its pixels. Note that its small-omega
// branch, 1 + w^2 r^2/3 - w^2/12, is the expansion of the *inverse* map (the
// forward one is 1 - w^2 r^2/3 + w^2/12); COLMAP 3.8 uses it for both directions.
double FovFactor(double omega, double radius2) {
  constexpr double kFovEpsilon = 1e-4;  // COLMAP's "chosen arbitrarily" threshold
  const double omega2 = omega * omega;
  if (omega2 < kFovEpsilon) {
    return (omega2 * radius2) / 3.0 - omega2 / 12.0 + 1.0;
  }
  if (radius2 < kFovEpsilon) {
    const double tan_half_omega = std::tan(omega / 2.0);
    return (-2.0 * tan_half_omega * (4.0 * radius2 * tan_half_omega * tan_half_omega - 3.0)) /
           (3.0 * omega);
  }
  const double radius = std::sqrt(radius2);
  const double numerator = std::atan(radius * 2.0 * std::tan(omega / 2.0));
  return numerator / (radius * omega);
}

// The jump of the FOV map at COLMAP's r^2 = 1e-4 seam (Taylor vs closed form). No
// point maps into the jump, so undistortion can only get within it of the target.
double FovSeamGap(double omega) {
  if (omega * omega < 1e-4) return 0.0;  // one formula on both sides: continuous
  const double radius2 = 1e-4;
  const double radius = 1e-2;
  const double tan_half_omega = std::tan(omega / 2.0);
  const double taylor =
      (-2.0 * tan_half_omega * (4.0 * radius2 * tan_half_omega * tan_half_omega - 3.0)) /
      (3.0 * omega);
  const double closed = std::atan(radius * 2.0 * tan_half_omega) / (radius * omega);
  return radius * std::abs(closed - taylor);
}

}  // namespace

std::string_view CameraModelName(CameraModelId model) { return Info(model).name; }

std::optional<CameraModelId> CameraModelFromName(std::string_view name) {
  for (const ModelInfo& info : kModels) {
    if (info.name == name) return info.id;
  }
  return std::nullopt;
}

std::optional<CameraModelId> CameraModelFromInt(int id) {
  if (id < 0 || id >= static_cast<int>(kModels.size())) return std::nullopt;
  return kModels[id].id;
}

int CameraModelNumParams(CameraModelId model) { return Info(model).num_params; }

std::vector<CameraModelId> AllCameraModels() {
  std::vector<CameraModelId> models;
  for (const ModelInfo& info : kModels) models.push_back(info.id);
  return models;
}

double FocalX(const CameraIntrinsics& camera) { return camera.params[0]; }

double FocalY(const CameraIntrinsics& camera) {
  return Info(camera.model).num_focals == 2 ? camera.params[1] : camera.params[0];
}

double PrincipalX(const CameraIntrinsics& camera) {
  return camera.params[Info(camera.model).num_focals];
}

double PrincipalY(const CameraIntrinsics& camera) {
  return camera.params[Info(camera.model).num_focals + 1];
}

bool IsPinhole(const CameraIntrinsics& camera) {
  return camera.model == CameraModelId::kSimplePinhole || camera.model == CameraModelId::kPinhole;
}

PinholeCamera PinholeOf(const CameraIntrinsics& c) {
  return {c.width, c.height, FocalX(c), FocalY(c), PrincipalX(c), PrincipalY(c)};
}

CameraIntrinsics AsPinholeIntrinsics(const PinholeCamera& c) {
  return {CameraModelId::kPinhole, c.width, c.height, {c.fx, c.fy, c.cx, c.cy}};
}

Eigen::Vector2d DistortNormalized(const CameraIntrinsics& camera, const Eigen::Vector2d& xy) {
  const double u = xy.x();
  const double v = xy.y();
  const double* k = camera.params.data() + ExtraBegin(camera.model);
  switch (camera.model) {
    case CameraModelId::kSimplePinhole:
    case CameraModelId::kPinhole:
      return xy;
    case CameraModelId::kSimpleRadial: {
      const double r2 = u * u + v * v;
      const double radial = k[0] * r2;
      return {u + u * radial, v + v * radial};
    }
    case CameraModelId::kRadial: {
      const double r2 = u * u + v * v;
      const double radial = k[0] * r2 + k[1] * r2 * r2;
      return {u + u * radial, v + v * radial};
    }
    case CameraModelId::kOpenCV: {
      const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3];
      const double u2 = u * u;
      const double uv = u * v;
      const double v2 = v * v;
      const double r2 = u2 + v2;
      const double radial = k1 * r2 + k2 * r2 * r2;
      const double du = u * radial + 2.0 * p1 * uv + p2 * (r2 + 2.0 * u2);
      const double dv = v * radial + 2.0 * p2 * uv + p1 * (r2 + 2.0 * v2);
      return {u + du, v + dv};
    }
    case CameraModelId::kOpenCVFisheye:
      return DistortFisheye(u, v, [k](double theta) {
        const double theta2 = theta * theta;
        const double theta4 = theta2 * theta2;
        const double theta6 = theta4 * theta2;
        const double theta8 = theta4 * theta4;
        return theta * (1.0 + k[0] * theta2 + k[1] * theta4 + k[2] * theta6 + k[3] * theta8);
      });
    case CameraModelId::kFullOpenCV: {
      const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3];
      const double k3 = k[4], k4 = k[5], k5 = k[6], k6 = k[7];
      const double u2 = u * u;
      const double uv = u * v;
      const double v2 = v * v;
      const double r2 = u2 + v2;
      const double r4 = r2 * r2;
      const double r6 = r4 * r2;
      // Rational radial term; unlike OPENCV, FULL_OPENCV's radial includes the 1
      // and subtracts u again, so its du is "distorted - u" as well.
      const double radial =
          (1.0 + k1 * r2 + k2 * r4 + k3 * r6) / (1.0 + k4 * r2 + k5 * r4 + k6 * r6);
      const double du = u * radial + 2.0 * p1 * uv + p2 * (r2 + 2.0 * u2) - u;
      const double dv = v * radial + 2.0 * p2 * uv + p1 * (r2 + 2.0 * v2) - v;
      return {u + du, v + dv};
    }
    case CameraModelId::kFOV: {
      // COLMAP's FOV "Distortion" returns the distorted point itself, not a delta.
      const double factor = FovFactor(k[0], u * u + v * v);
      return {u * factor, v * factor};
    }
    case CameraModelId::kSimpleRadialFisheye:
      return DistortFisheye(u, v, [k](double theta) {
        const double theta2 = theta * theta;
        return theta * (1.0 + k[0] * theta2);
      });
    case CameraModelId::kRadialFisheye:
      return DistortFisheye(u, v, [k](double theta) {
        const double theta2 = theta * theta;
        const double theta4 = theta2 * theta2;
        return theta * (1.0 + k[0] * theta2 + k[1] * theta4);
      });
    case CameraModelId::kThinPrismFisheye: {
      // First the equidistant mapping (u,v) -> theta * (u,v) / r, then OpenCV-like
      // radial/tangential terms plus thin-prism terms on those coordinates.
      const double r = std::sqrt(u * u + v * v);
      double uu = u;
      double vv = v;
      if (r > kEpsilon) {
        const double theta = std::atan(r);
        uu = theta * u / r;
        vv = theta * v / r;
      }
      const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3];
      const double k3 = k[4], k4 = k[5], sx1 = k[6], sy1 = k[7];
      const double u2 = uu * uu;
      const double uv = uu * vv;
      const double v2 = vv * vv;
      const double r2 = u2 + v2;
      const double r4 = r2 * r2;
      const double r6 = r4 * r2;
      const double r8 = r6 * r2;
      const double radial = k1 * r2 + k2 * r4 + k3 * r6 + k4 * r8;
      const double du = uu * radial + 2.0 * p1 * uv + p2 * (r2 + 2.0 * u2) + sx1 * r2;
      const double dv = vv * radial + 2.0 * p2 * uv + p1 * (r2 + 2.0 * v2) + sy1 * r2;
      return {uu + du, vv + dv};
    }
  }
  throw Error(StrCat("camera model id ", static_cast<int>(camera.model), " does not exist"));
}

Eigen::Vector2d UndistortNormalized(const CameraIntrinsics& camera,
                                    const Eigen::Vector2d& xy_distorted) {
  if (IsPinhole(camera)) return xy_distorted;
  if (!xy_distorted.allFinite()) {
    throw Error(StrCat("UndistortNormalized: input (", xy_distorted.x(), ", ", xy_distorted.y(),
                       ") is not finite"));
  }

  // COLMAP's own formulas are not everywhere smooth: FOV switches to a Taylor series at
  // r = 0.01 with a small jump, and targets inside the jump have no preimage; there the
  // seam point is accepted.
  const double seam = camera.model == CameraModelId::kFOV ? FovSeamGap(camera.params[ExtraBegin(camera.model)]) : 0.0;
  double error = 0.0;
  const std::optional<Eigen::Vector2d> x = InvertLensMap(
      [&](const Eigen::Vector2d& p) { return DistortNormalized(camera, p); }, xy_distorted, seam, &error);
  if (x) return *x;
  throw Error(StrCat("UndistortNormalized: ", CameraModelName(camera.model),
                     " did not converge for distorted point (", xy_distorted.x(), ", ",
                     xy_distorted.y(), "): residual ", error,
                     " (is the point outside the lens' valid field of view?)"));
}

Eigen::Vector2d ImageFromCamera(const CameraIntrinsics& camera, const Eigen::Vector3d& x_in_cam) {
  const Eigen::Vector2d normalized(x_in_cam.x() / x_in_cam.z(), x_in_cam.y() / x_in_cam.z());
  const Eigen::Vector2d distorted = DistortNormalized(camera, normalized);
  return {FocalX(camera) * distorted.x() + PrincipalX(camera),
          FocalY(camera) * distorted.y() + PrincipalY(camera)};
}

Eigen::Vector2d CameraFromImage(const CameraIntrinsics& camera, const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d distorted((pixel.x() - PrincipalX(camera)) / FocalX(camera),
                                  (pixel.y() - PrincipalY(camera)) / FocalY(camera));
  return UndistortNormalized(camera, distorted);
}

void CheckIntrinsics(const CameraIntrinsics& camera, const std::filesystem::path& file,
                     std::string_view field) {
  const std::optional<CameraModelId> model = CameraModelFromInt(static_cast<int>(camera.model));
  if (!model) {
    ThrowIn(file, field, StrCat("unknown camera model id ", static_cast<int>(camera.model)));
  }
  const int num_params = CameraModelNumParams(*model);
  if (static_cast<int>(camera.params.size()) != num_params) {
    ThrowIn(file, field,
            StrCat(CameraModelName(*model), " needs ", num_params, " params, got ",
                   camera.params.size()));
  }
  if (camera.width <= 0) ThrowIn(file, field, StrCat("width must be > 0 (got ", camera.width, ")"));
  if (camera.height <= 0) {
    ThrowIn(file, field, StrCat("height must be > 0 (got ", camera.height, ")"));
  }
  for (size_t i = 0; i < camera.params.size(); ++i) {
    if (!std::isfinite(camera.params[i])) {
      ThrowIn(file, field, StrCat("params[", i, "] is not finite (", camera.params[i], ")"));
    }
  }
  if (!(FocalX(camera) > 0.0) || !(FocalY(camera) > 0.0)) {
    ThrowIn(file, field,
            StrCat("focal length must be > 0 (got ", FocalX(camera), ", ", FocalY(camera), ")"));
  }
}

}  // namespace ulr
