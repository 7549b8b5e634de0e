#include "pipeline/eval/pose_comparison.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "io/core/error.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

// Cameras on a ring looking at the origin.
std::map<std::string, Rigid3> Ring(int count) {
  std::map<std::string, Rigid3> ring;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * M_PI * i / count;
    ring[StrCat("v", i)] = LookAt(Vector3d(3 * std::cos(a), 3 * std::sin(a), 0.3 * (i % 3)),
                                         Vector3d::Zero(), Vector3d::UnitZ());
  }
  return ring;
}

// The same cameras in a frame where x_model = (R^T (x_ref - t)) / s.
std::map<std::string, Rigid3> InOtherFrame(const std::map<std::string, Rigid3>& ref, double s,
                                           const Eigen::Matrix3d& r, const Vector3d& t) {
  std::map<std::string, Rigid3> out;
  for (const auto& [name, cam_from_ref] : ref) {
    // x_cam = R_c x_ref + t_c = R_c (s R x_model + t) + t_c; depth scale 1/s.
    out[name] = {cam_from_ref.rotation * r, (cam_from_ref.rotation * t + cam_from_ref.translation) / s};
  }
  return out;
}

TEST(PoseComparison, RecoversASimilarityExactly) {
  const auto reference = Ring(12);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const auto model = InOtherFrame(reference, 0.25, r, Vector3d(100, -50, 7));
  const PoseComparison c = ComparePoses(model, reference);
  EXPECT_EQ(c.views.size(), 12u);
  EXPECT_NEAR(c.reference_from_model.scale, 0.25, 1e-12);
  EXPECT_LT(c.worst_rotation_deg, 1e-9);
  EXPECT_LT(c.worst_center_error, 1e-9);
  EXPECT_LT(c.common_rotation_deg, 1e-9);
}

// CamFromModel carries a reference camera into the model frame: the same ray through
// each pixel, depths scaled by 1/s, and CamFromReference takes it back.
TEST(PoseComparison, CarriesCamerasBothWaysThroughTheSimilarity) {
  Similarity3 sim;
  sim.scale = 0.25;
  sim.rotation = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  sim.translation = Vector3d(100, -50, 7);
  const Rigid3 cam_from_ref = LookAt(Vector3d(3, 1, 0.5) + sim.translation, sim.translation, Vector3d::UnitZ());
  const Rigid3 cam_from_model = sim.CamFromModel(cam_from_ref);
  for (const Vector3d& x_model : {Vector3d(0.1, 0.2, 0.3), Vector3d(-2, 1, 4), Vector3d(5, -3, 1)}) {
    const Vector3d in_ref = cam_from_ref * sim.Apply(x_model), in_model = cam_from_model * x_model;
    EXPECT_LT((in_ref / sim.scale - in_model).norm(), 1e-12 * in_model.norm());
  }
  const Rigid3 back = sim.CamFromReference(cam_from_model);
  EXPECT_LT((back.rotation - cam_from_ref.rotation).norm(), 1e-12);
  EXPECT_LT((back.translation - cam_from_ref.translation).norm(), 1e-9);
}

TEST(PoseComparison, FindsTheOneBadCameraAndTheCommonTilt) {
  const auto reference = Ring(12);
  auto model = reference;
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.5 * M_PI / 180, Vector3d::UnitX()).toRotationMatrix();
  model["v3"].rotation = tilt * model["v3"].rotation;
  model["v3"].translation = tilt * model["v3"].translation;  // same centre, turned 0.5 deg
  PoseComparison c = ComparePoses(model, reference);
  EXPECT_NEAR(c.worst_rotation_deg, 0.5, 1e-9);
  EXPECT_LT(c.median_rotation_deg, 1e-9);
  EXPECT_LT(c.worst_center_error, 1e-9);
  // Every camera turned the same way (a principal point that is off does this).
  for (auto& [name, pose] : model) {
    pose = {tilt * reference.at(name).rotation, tilt * reference.at(name).translation};
  }
  c = ComparePoses(model, reference);
  EXPECT_NEAR(c.common_rotation_deg, 0.5, 1e-9);
  EXPECT_NEAR(c.median_rotation_deg, 0.5, 1e-9);
}

TEST(PoseComparison, SplitsTheWorstCentreErrorAlongTheOpticalAxis) {
  const auto reference = Ring(24);
  for (const bool along : {true, false}) {
    auto model = reference;
    // Move v5 by 0.01: towards what it looks at, or sideways (the camera's x axis).
    const Rigid3& v5 = reference.at("v5");
    const Vector3d direction = along ? Vector3d(v5.rotation.row(2).transpose()) : Vector3d(v5.rotation.row(0).transpose());
    const Vector3d center = CameraCenter(v5) + 0.01 * direction;
    model["v5"].translation = -(v5.rotation * center);
    const PoseComparison c = ComparePoses(model, reference);
    ASSERT_EQ(c.worst_center_view, "v5");
    // The alignment spreads a little of the offset over all 24 cameras.
    EXPECT_NEAR(c.worst_center_error, 0.01, 0.001);
    EXPECT_NEAR(c.worst_center_error_along_axis, along ? 0.01 : 0.0, 0.001);
    EXPECT_NE(FormatPoseComparison(c, 1.0).find("along its optical axis"), std::string::npos);
  }
}

TEST(PoseComparison, ReportsMissingCamerasAndRefusesDegenerateSets) {
  auto reference = Ring(6);
  auto model = reference;
  model.erase("v2");
  EXPECT_EQ(ComparePoses(model, reference).only_in_reference, std::vector<std::string>{"v2"});
  std::map<std::string, Rigid3> line;
  for (int i = 0; i < 4; ++i) line[StrCat("c", i)] = {Eigen::Matrix3d::Identity(), Vector3d(i, 0, 0)};
  EXPECT_THROW(ComparePoses(line, line), Error);
  // Far from the origin (a georeferenced capture): a line stays a line, a ring a ring.
  std::map<std::string, Rigid3> far_line, far_ring;
  for (int i = 0; i < 4; ++i) {
    far_line[StrCat("c", i)] = {Eigen::Matrix3d::Identity(), Vector3d(1e6 + i, 2e6 + 0.5 * i, 3e6)};
  }
  EXPECT_THROW(ComparePoses(far_line, far_line), Error);
  for (const auto& [name, pose] : reference) {
    far_ring[name] = {pose.rotation, pose.translation - pose.rotation * Vector3d(1e6, 2e6, 3e6)};
  }
  EXPECT_LT(ComparePoses(far_ring, far_ring).worst_center_error, 1e-6);
  std::map<std::string, Rigid3> two(reference.begin(), std::next(reference.begin(), 2));
  EXPECT_THROW(ComparePoses(two, reference), Error);
}

}  // namespace
}  // namespace ulr
