#include "io/agisoft/agisoft_camera.h"

#include "io/core/error.h"
#include "io/geometry/lens_inverse.h"

namespace ulr {

AgisoftCalibration FromLegacy(const LegacyAgisoftCalibration& l) {
  AgisoftCalibration c;
  c.width = l.width;
  c.height = l.height;
  c.f = l.fy;
  c.b1 = l.fx - l.fy;
  c.b2 = l.skew;
  c.cx = l.cx - 0.5 * l.width;
  c.cy = l.cy - 0.5 * l.height;
  c.k1 = l.k1;
  c.k2 = l.k2;
  c.k3 = l.k3;
  c.k4 = l.k4;
  c.p1 = l.p2;  // legacy p2 multiplies (r^2 + 2x^2), as the current p1 does
  c.p2 = l.p1;
  return c;
}

Eigen::Vector2d AgisoftDistort(const AgisoftCalibration& c, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2, r8 = r4 * r4;
  const double radial = 1.0 + c.k1 * r2 + c.k2 * r4 + c.k3 * r6 + c.k4 * r8;
  const double tangential_scale = 1.0 + c.p3 * r2 + c.p4 * r4;
  return {x * radial + (c.p1 * (r2 + 2.0 * x * x) + 2.0 * c.p2 * x * y) * tangential_scale,
          y * radial + (c.p2 * (r2 + 2.0 * y * y) + 2.0 * c.p1 * x * y) * tangential_scale};
}

Eigen::Vector2d AgisoftImageFromCamera(const AgisoftCalibration& c, const Eigen::Vector3d& x_in_cam) {
  const Eigen::Vector2d d = AgisoftDistort(c, {x_in_cam.x() / x_in_cam.z(), x_in_cam.y() / x_in_cam.z()});
  return {0.5 * c.width + c.cx + d.x() * (c.f + c.b1) + d.y() * c.b2, 0.5 * c.height + c.cy + d.y() * c.f};
}

Eigen::Vector2d AgisoftCameraFromImage(const AgisoftCalibration& c, const Eigen::Vector2d& pixel) {
  if (!(c.f != 0.0) || !(c.f + c.b1 != 0.0)) throw Error("Agisoft calibration: zero focal length");
  const double yd = (pixel.y() - 0.5 * c.height - c.cy) / c.f;
  const double xd = (pixel.x() - 0.5 * c.width - c.cx - yd * c.b2) / (c.f + c.b1);
  double residual = 0.0;
  const auto ideal = InvertLensMap([&](const Eigen::Vector2d& p) { return AgisoftDistort(c, p); }, {xd, yd}, 0.0,
                                   &residual);
  if (!ideal) {
    throw Error(StrCat("Agisoft calibration: the lens does not invert at pixel (", pixel.x(), ", ", pixel.y(),
                       "), residual ", residual, " (outside its valid field of view?)"));
  }
  return *ideal;
}

}  // namespace ulr
