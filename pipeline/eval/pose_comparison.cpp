#include "pipeline/eval/pose_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/statistics.h"
#include "io/geometry/angles.h"

namespace ulr {
namespace {


// Angle of a rotation matrix from its quaternion: acos of the trace loses all precision
// near 0, which is exactly where well-aligned poses are.
double RotationAngleDeg(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return Degrees(2.0 * std::atan2(q.vec().norm(), std::abs(q.w())));
}

}  // namespace

PoseComparison ComparePoses(const std::map<std::string, Rigid3>& model,
                            const std::map<std::string, Rigid3>& reference) {
  PoseComparison out;
  std::vector<std::string> names;
  for (const auto& [name, pose] : reference) {
    if (model.count(name)) names.push_back(name);
    else out.only_in_reference.push_back(name);
  }
  if (names.size() < 3) {
    throw Error(StrCat("pose comparison: ", names.size(), " cameras in common by name; at least 3 needed"));
  }
  const int n = static_cast<int>(names.size());
  Eigen::Matrix3Xd from(3, n), to(3, n);
  for (int i = 0; i < n; ++i) {
    from.col(i) = CameraCenter(model.at(names[static_cast<size_t>(i)]));
    to.col(i) = CameraCenter(reference.at(names[static_cast<size_t>(i)]));
  }
  // Collinear centres leave the rotation about their line free. The spread is read from
  // the 3x3 scatter's eigenvalues (squared singular values of the centred centres), not
  // from an SVD of the 3xN matrix: that one costs half a minute to compile. Squaring
  // halves the digits, so the test asks for 1e-6 of the largest spread, not 1e-9.
  const Eigen::Matrix3Xd centred = from.colwise() - from.rowwise().mean();
  const Eigen::Vector3d variance =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(centred * centred.transpose(), Eigen::EigenvaluesOnly)
          .eigenvalues()
          .reverse()
          .cwiseMax(0.0);
  const Eigen::Vector3d spread = variance.cwiseSqrt();
  if (!(spread(1) > 1e-6 * std::max(spread(0), 1e-300))) {
    throw Error("pose comparison: the camera centres are collinear; no unique alignment");
  }
  const Eigen::Matrix4d sim = Eigen::umeyama(from, to, true);
  const Eigen::Matrix3d sr = sim.topLeftCorner<3, 3>();
  Similarity3& s = out.reference_from_model;
  s.scale = std::cbrt(sr.determinant());
  s.rotation = sr / s.scale;
  s.translation = sim.topRightCorner<3, 1>();

  std::vector<double> rotations, centers;
  Eigen::Matrix3d residual_sum = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const std::string& name = names[static_cast<size_t>(i)];
    const Rigid3 aligned = s.CamFromReference(model.at(name));
    PoseError e;
    e.name = name;
    const Eigen::Matrix3d residual = reference.at(name).rotation * aligned.rotation.transpose();
    residual_sum += residual;
    e.rotation_deg = RotationAngleDeg(residual);
    const Eigen::Vector3d center_offset = s.Apply(from.col(i)) - to.col(i);
    e.center_error = center_offset.norm();
    e.center_error_along_axis = std::abs(center_offset.dot(reference.at(name).rotation.row(2).transpose()));
    rotations.push_back(e.rotation_deg);
    centers.push_back(e.center_error);
    out.views.push_back(e);
  }
  // The rotation nearest (chordal L2) to the mean residual: a large common part means the
  // orientations disagree with the centres as a whole, e.g. a principal point that is off.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(residual_sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d common = svd.matrixU() * svd.matrixV().transpose();
  if (common.determinant() < 0) {
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    flip(2, 2) = -1;
    common = svd.matrixU() * flip * svd.matrixV().transpose();
  }
  out.common_rotation_deg = RotationAngleDeg(common);
  std::vector<double> beyond_common;
  for (int i = 0; i < n; ++i) {
    const PoseError& e = out.views[static_cast<size_t>(i)];
    const Eigen::Matrix3d residual =
        reference.at(e.name).rotation * s.CamFromReference(model.at(e.name)).rotation.transpose();
    beyond_common.push_back(RotationAngleDeg(common.transpose() * residual));
  }
  out.median_rotation_beyond_common_deg = Median(beyond_common);
  out.median_rotation_deg = Median(rotations);
  const auto worst_rotation = std::max_element(rotations.begin(), rotations.end());
  out.worst_rotation_deg = *worst_rotation;
  out.worst_rotation_view = names[static_cast<size_t>(worst_rotation - rotations.begin())];
  out.median_center_error = Median(centers);
  const auto worst_center = std::max_element(centers.begin(), centers.end());
  out.worst_center_error = *worst_center;
  out.worst_center_view = names[static_cast<size_t>(worst_center - centers.begin())];
  out.worst_center_error_along_axis = out.views[static_cast<size_t>(worst_center - centers.begin())].center_error_along_axis;
  return out;
}

CameraPoses ReadCameraPoses(const std::filesystem::path& bundle_or_model) {
  CameraPoses out;
  if (std::filesystem::exists(bundle_or_model / kBundleFileName)) {
    const Bundle bundle = ReadBundle(bundle_or_model);
    out.scene_radius = bundle.scene.radius;
    const auto add = [&](const BundleView& v) { out.cam_from_world[v.name] = CamFromWorld(v.cam_from_local, bundle.origin); };
    for (const BundleView& v : bundle.views) add(v);
    for (const BundleView& v : bundle.heldout_views) add(v);
  } else {
    const ColmapModel model = ReadColmapModel(bundle_or_model);
    // Bundles name views by their photo's stem; match COLMAP's file names the same way.
    for (const auto& [id, image] : model.images) {
      out.cam_from_world[std::filesystem::path(image.name).replace_extension().string()] = image.CamFromWorld();
    }
  }
  return out;
}

std::string FormatPoseComparison(const PoseComparison& c, double radius) {
  std::string s = StrCat(c.views.size(), " cameras compared after a similarity alignment (scale ",
                         Fixed(c.reference_from_model.scale, 6), ")\n");
  s += StrCat("  rotation: median ", Fixed(c.median_rotation_deg, 4), " deg, worst ", Fixed(c.worst_rotation_deg, 4),
              " deg (", c.worst_rotation_view, "); common to all ", Fixed(c.common_rotation_deg, 4),
              " deg, median beyond it ", Fixed(c.median_rotation_beyond_common_deg, 4), " deg\n");
  if (radius > 0) {
    s += StrCat("  centre:   median ", Fixed(100.0 * c.median_center_error / radius, 3), "%, worst ",
                Fixed(100.0 * c.worst_center_error / radius, 3), "% of the scene radius (", c.worst_center_view, ", ",
                Fixed(100.0 * c.worst_center_error_along_axis / radius, 3), "% along its optical axis)\n");
  } else {
    s += StrCat("  centre:   median ", c.median_center_error, ", worst ", c.worst_center_error, " (",
                c.worst_center_view, ", ", c.worst_center_error_along_axis, " along its optical axis; reference units)\n");
  }
  std::vector<PoseError> off = c.views;
  std::erase_if(off, [](const PoseError& e) { return e.rotation_deg <= 1.0; });
  std::sort(off.begin(), off.end(), [](const PoseError& a, const PoseError& b) { return a.rotation_deg > b.rotation_deg; });
  if (!off.empty()) {
    s += StrCat("  ", off.size(), " views off by more than 1 deg:");
    for (size_t i = 0; i < off.size() && i < 12; ++i) s += StrCat(" ", off[i].name, " (", Fixed(off[i].rotation_deg, 2), ")");
    s += off.size() > 12 ? " ...\n" : "\n";
  }
  if (!c.only_in_reference.empty()) {
    s += StrCat("  not in the model: ", c.only_in_reference.size(), " (", c.only_in_reference.front(),
                c.only_in_reference.size() > 1 ? ", ...)" : ")", "\n");
  }
  return s;
}

}  // namespace ulr
