// Rigid transforms in double precision, named after the frames they map between:
// x_in_cam = cam_from_world * x_in_world. Adjacent frame names cancel when composed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ulr {

struct Rigid3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  Rigid3 operator*(const Rigid3& b_from_a) const {
    return {rotation * b_from_a.rotation, rotation * b_from_a.translation + translation};
  }
  Eigen::Matrix4d Matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
};

inline Rigid3 Inverse(const Rigid3& b_from_a) {
  Rigid3 a_from_b;
  a_from_b.rotation = b_from_a.rotation.transpose();
  a_from_b.translation = -(a_from_b.rotation * b_from_a.translation);
  return a_from_b;
}

// Where a camera with pose cam_from_world sits in the world: C = -R^T t.
inline Eigen::Vector3d CameraCenter(const Rigid3& cam_from_world) {
  return -(cam_from_world.rotation.transpose() * cam_from_world.translation);
}

// Bundles keep geometry re-centred, x_local = x_world - origin, so that it converts to
// float for the GPU without losing precision. These carry a camera pose between the two.
inline Rigid3 CamFromLocal(const Rigid3& cam_from_world, const Eigen::Vector3d& origin) {
  // x_cam = R x_world + t = R (x_local + origin) + t
  return {cam_from_world.rotation, cam_from_world.translation + cam_from_world.rotation * origin};
}
inline Rigid3 CamFromWorld(const Rigid3& cam_from_local, const Eigen::Vector3d& origin) {
  return {cam_from_local.rotation, cam_from_local.translation - cam_from_local.rotation * origin};
}

// A camera at `eye` looking at `target`, image y axis towards -up (x right, y down,
// z forward: the OpenCV/COLMAP camera frame).
inline Rigid3 LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.squaredNorm() < 1e-24) x = z.unitOrthogonal();  // looking straight along up
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Rigid3 cam_from_world;
  cam_from_world.rotation.row(0) = x.transpose();
  cam_from_world.rotation.row(1) = y.transpose();
  cam_from_world.rotation.row(2) = z.transpose();
  cam_from_world.translation = -(cam_from_world.rotation * eye);
  return cam_from_world;
}

}  // namespace ulr
