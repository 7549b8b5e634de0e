// Similarity transforms (scale, rotation, translation) in double precision:
// x_reference = scale * rotation * x_model + translation. They carry one frame into
// another of a different scale: a reconstruction onto its ground truth, an Agisoft
// chunk or component into world coordinates.
#pragma once

#include <Eigen/Core>

#include "io/geometry/rigid3.h"

namespace ulr {

struct Similarity3 {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }

  // A model camera expressed in the reference frame (same image, same projection up to
  // the depth scale). x_model = R^T (x_ref - t) / s, so
  // cam_from_ref = (R_c R^T, s t_c - R_c R^T t), depth scaled by s.
  Rigid3 CamFromReference(const Rigid3& cam_from_model) const {
    Rigid3 out;
    out.rotation = cam_from_model.rotation * rotation.transpose();
    out.translation = scale * cam_from_model.translation - out.rotation * translation;
    return out;
  }

  // The inverse: a reference camera expressed in the model frame. x_ref = s R x_model + t,
  // so x_cam = s R_c R x_model + R_c t + t_c: (R_c R, (R_c t + t_c) / s), depth over s.
  Rigid3 CamFromModel(const Rigid3& cam_from_reference) const {
    Rigid3 out;
    out.rotation = cam_from_reference.rotation * rotation;
    out.translation = (cam_from_reference.rotation * translation + cam_from_reference.translation) / scale;
    return out;
  }

  bool operator==(const Similarity3&) const = default;
};

}  // namespace ulr
