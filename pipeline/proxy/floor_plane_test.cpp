#include "pipeline/proxy/floor_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace ulr {
namespace {

constexpr double kFloorPi = 3.14159265358979323846;

// A ball of points (the object) standing on z = 0, a ring of cameras above the floor.
struct FloorCapture {
  std::vector<Eigen::Vector3d> object, off_object, cameras;
};
FloorCapture TurntableCapture(const Eigen::Matrix3d& turn, const Eigen::Vector3d& shift) {
  FloorCapture c;
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d d(normal(random), normal(random), normal(random));
    c.object.push_back(turn * (Eigen::Vector3d(0, 0, 1.02) + d.normalized()) + shift);
  }
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 600; ++i) {  // a table top 4 wide, measured to 0.2% of the object's size
    c.off_object.push_back(turn * Eigen::Vector3d(4 * unit(random), 4 * unit(random), 0.004 * unit(random)) + shift);
  }
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * kFloorPi * i / 12;
    c.cameras.push_back(turn * Eigen::Vector3d(5 * std::cos(a), 5 * std::sin(a), 1.5) + shift);
  }
  return c;
}

TEST(FindFloor, FindsTheTableUnderATurntableCaptureWhereverTheFrameIs) {
  // Any orientation and a far-off origin (a georeferenced chunk): the plane is the same.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (const Eigen::Vector3d& shift : std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero(), Eigen::Vector3d(4.1e5, -2.7e6, 310.0)}) {
    FloorCapture c = TurntableCapture(turn, shift);
    // Room points off the table: a far wall, scattered.
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < 150; ++i) c.off_object.push_back(turn * Eigen::Vector3d(9 + unit(random), 6 * unit(random), 3 + 2 * unit(random)) + shift);
    const std::optional<FloorPlane> floor = FindFloor(c.object, c.off_object, c.cameras);
    ASSERT_TRUE(floor.has_value());
    EXPECT_GT(floor->normal.dot(turn.col(2)), 1.0 - 1e-5) << "the normal is up, towards the cameras";
    EXPECT_NEAR(floor->Height(shift), 0.0, 1e-3);
    EXPECT_EQ(floor->inliers, 600u) << "the table's points and none of the wall's";
    for (const Eigen::Vector3d& x : c.off_object) {
      const bool on_table = std::abs((turn.transpose() * (x - shift)).z()) < 0.01;
      EXPECT_EQ(floor->Holds(x), on_table);
    }
  }
}

TEST(FindFloor, NoFloorWithoutAPlaneOfManyPointsThatTheObjectAndCamerasAreAbove) {
  const FloorCapture c = TurntableCapture(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  // Too few points on the plane: a few table points among a scattered room.
  std::vector<Eigen::Vector3d> sparse_table(c.off_object.begin(), c.off_object.begin() + 40);
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) sparse_table.emplace_back(6 * unit(random), 6 * unit(random), 3 * unit(random) + 2);
  EXPECT_FALSE(FindFloor(c.object, sparse_table, c.cameras).has_value());

  // A plane through the object's middle (a stand's plate behind a shell, cut by it) is no floor.
  FloorCapture cut = c;
  for (Eigen::Vector3d& x : cut.off_object) x.z() += 1.0;
  EXPECT_FALSE(FindFloor(cut.object, cut.off_object, cut.cameras).has_value());

  // Cameras on both sides (a capture from below the table's level too).
  FloorCapture below = c;
  below.cameras.emplace_back(5, 0, -1);
  EXPECT_FALSE(FindFloor(below.object, below.off_object, below.cameras).has_value());

  // A stand: points on a post under the object, a line's worth of any plane.
  std::vector<Eigen::Vector3d> post;
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * kFloorPi * i / 37.0;
    post.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), -1.0 + 1.0 * i / 200.0);
  }
  EXPECT_FALSE(FindFloor(c.object, post, c.cameras).has_value());

  // Degenerate input: nothing, or all points on one spot.
  EXPECT_FALSE(FindFloor({}, c.off_object, c.cameras).has_value());
  EXPECT_FALSE(FindFloor(c.object, std::vector<Eigen::Vector3d>(100, Eigen::Vector3d(1, 1, 0)), c.cameras).has_value());
  EXPECT_FALSE(FindFloor(c.object, c.off_object, {}).has_value());
}

}  // namespace
}  // namespace ulr
