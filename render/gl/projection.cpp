#include "render/gl/projection.h"

#include <algorithm>

namespace ulr {

Eigen::Matrix4d ClipFromCamera(const PinholeCamera& camera, double near, double far) {
  const double w = camera.width;
  const double h = camera.height;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 * camera.fx / w;
  m(0, 2) = 2.0 * camera.cx / w - 1.0;
  m(1, 1) = 2.0 * camera.fy / h;
  m(1, 2) = 2.0 * camera.cy / h - 1.0;
  m(2, 2) = (far + near) / (far - near);
  m(2, 3) = -2.0 * far * near / (far - near);
  m(3, 2) = 1.0;
  return m;
}

Eigen::Matrix4d ClipAroundSphere(const PinholeCamera& camera, const Rigid3& cam_from_frame, double radius,
                                 double margin) {
  const double distance = CameraCenter(cam_from_frame).norm();
  const double near = std::max(1e-4 * radius, distance - margin * radius);
  const double far = distance + margin * radius;
  return ClipFromCamera(camera, near, far) * cam_from_frame.Matrix();
}

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

}  // namespace ulr
