#include "render/lumigraph/view_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "render/lumigraph/blend_weights.h"

namespace ulr {
namespace {

constexpr double kSelectionPi = 3.14159265358979323846;

double TrueAngle(const Eigen::Vector3d& p, const Eigen::Vector3d& camera, const Eigen::Vector3d& eye) {
  const Eigen::Vector3d u = camera - p, v = eye - p;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}
double TrueLogWeight(const Eigen::Vector3d& p, const Eigen::Vector3d& camera, const Eigen::Vector3d& eye, double alpha) {
  return static_cast<double>(LogImprovedWeightReference(
      static_cast<long double>(OneMinusCosine((camera - p).normalized(), (eye - p).normalized())),
      static_cast<long double>(alpha)));
}

// Points of the ball: its centre, its surface, inside.
std::vector<Eigen::Vector3d> PointsOf(const TileBall& ball, std::mt19937_64& random, int count) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points = {ball.center};
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    const double r = i % 2 ? ball.radius : ball.radius * std::cbrt(unit(random));
    points.push_back(ball.center + r * d);
  }
  return points;
}

// A capture round an object at the origin: cameras on a sphere of radius 4 above the
// floor, a viewer among them, tiles on the object's surface (radius 1).
struct Rig {
  std::vector<Eigen::Vector3d> cameras;
  Eigen::Vector3d eye;
  TileBall tile;
};
Rig RandomRig(std::mt19937_64& random, int cameras, double tile_radius) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto on_sphere = [&](double radius) {
    Eigen::Vector3d d(normal(random), normal(random), std::abs(normal(random)));
    return Eigen::Vector3d(radius * d.normalized());
  };
  Rig rig;
  for (int i = 0; i < cameras; ++i) rig.cameras.push_back(on_sphere(4.0));
  rig.eye = on_sphere(3.0 + std::abs(normal(random)));
  rig.tile = {on_sphere(1.0), tile_radius};
  return rig;
}

TEST(ViewSelection, TheAngleAndWeightRangesHoldEveryPointOfTheTile) {
  std::mt19937_64 random(11);
  size_t checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double radius = std::pow(10.0, -3.0 + 3.0 * (trial % 10) / 10.0);  // 1e-3 .. 0.5 of the object
    const Rig rig = RandomRig(random, 8, radius);
    const std::vector<Eigen::Vector3d> points = PointsOf(rig.tile, random, 60);
    for (const Eigen::Vector3d& camera : rig.cameras) {
      const AngleRange angles = AngleRangeOverBall(rig.tile, camera, rig.eye);
      ASSERT_LE(angles.min, angles.max);
      for (const double alpha : {1.0, 13.0, 300.0, 1e4}) {
        const LogWeightRange w = ImprovedWeightRange(angles, alpha);
        for (const Eigen::Vector3d& p : points) {
          const double theta = TrueAngle(p, camera, rig.eye);
          EXPECT_GE(theta, angles.min - 1e-12);
          EXPECT_LE(theta, angles.max + 1e-12);
          const double log_w = TrueLogWeight(p, camera, rig.eye, alpha);
          // Rounding of the two routes to 1 - c: a relative 1e-9 of the weight.
          if (std::isfinite(log_w)) {
            EXPECT_LE(log_w, w.log_max + 1e-9 * (1.0 + std::abs(log_w)));
            EXPECT_GE(log_w, w.log_min - 1e-9 * (1.0 + std::abs(log_w)));
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 500000u);
}

TEST(ViewSelection, TheDroppedShareNeverExceedsItsBoundAnywhereOnTheTile) {
  std::mt19937_64 random(5);
  double largest_ratio = 0.0;  // true share / bound, over every point
  size_t dropped_total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double alpha = trial % 3 == 0 ? 13.0 : trial % 3 == 1 ? 60.0 : 800.0;
    const Rig rig = RandomRig(random, 66, 0.02 + 0.1 * (trial % 4));
    std::vector<LogWeightRange> ranges;
    for (const Eigen::Vector3d& c : rig.cameras) ranges.push_back(ImprovedWeightRange(AngleRangeOverBall(rig.tile, c, rig.eye), alpha));
    for (const double budget : {0.0, 1e-4, 1e-2}) {
      const ViewSelection s = SelectViews(ranges, budget);
      ASSERT_FALSE(s.kept.empty());
      EXPECT_LE(s.dropped_share_bound, budget);
      EXPECT_TRUE(std::is_sorted(s.kept.begin(), s.kept.end()));
      std::vector<bool> kept(ranges.size(), false);
      for (const uint32_t i : s.kept) kept[i] = true;
      dropped_total += ranges.size() - s.kept.size();
      for (const Eigen::Vector3d& p : PointsOf(rig.tile, random, 40)) {
        // The true share in the log domain, scaled by the largest weight at p.
        std::vector<double> logs;
        for (const Eigen::Vector3d& c : rig.cameras) logs.push_back(TrueLogWeight(p, c, rig.eye, alpha));
        const double top = *std::max_element(logs.begin(), logs.end());
        if (!std::isfinite(top)) continue;
        double all = 0.0, dropped = 0.0;
        for (size_t i = 0; i < logs.size(); ++i) {
          const double e = std::isfinite(logs[i]) ? std::exp(logs[i] - top) : 0.0;
          all += e;
          if (!kept[i]) dropped += e;
        }
        const double share = all > 0.0 ? dropped / all : 0.0;
        EXPECT_LE(share, s.dropped_share_bound * (1.0 + 1e-9) + 1e-300) << "trial " << trial << " budget " << budget;
        if (s.dropped_share_bound > 0.0) largest_ratio = std::max(largest_ratio, share / s.dropped_share_bound);
      }
      if (budget == 0.0) {
        // Exact: only views that weigh nothing anywhere on the tile (beyond 90 degrees).
        for (size_t i = 0; i < ranges.size(); ++i) {
          if (!kept[i]) {
            EXPECT_EQ(ranges[i].log_max, -std::numeric_limits<double>::infinity());
          }
        }
      }
    }
  }
  EXPECT_GT(dropped_total, 1000u) << "the budgets drop views";
  std::cout << "true dropped share / bound, at most: " << largest_ratio << "\n";
}

TEST(ViewSelection, TheEpipoleViewIsNeverDroppedAndAllWeightlessKeepsOne) {
  // A tile round the viewer's line to camera 0: camera 0 may be at the epipole.
  const Eigen::Vector3d eye(0, -5, 0);
  const TileBall tile{Eigen::Vector3d(0, 0, 0), 0.05};
  std::vector<Eigen::Vector3d> cameras = {Eigen::Vector3d(0, -4, 0)};
  for (int i = 1; i < 40; ++i) {
    const double a = 2 * kSelectionPi * i / 40;
    cameras.emplace_back(4 * std::sin(a), -4 * std::cos(a), 0.5);
  }
  std::vector<LogWeightRange> ranges;
  for (const Eigen::Vector3d& c : cameras) ranges.push_back(ImprovedWeightRange(AngleRangeOverBall(tile, c, eye), 500.0));
  EXPECT_EQ(ranges[0].log_max, std::numeric_limits<double>::infinity());
  const ViewSelection s = SelectViews(ranges, 0.5);
  EXPECT_TRUE(std::binary_search(s.kept.begin(), s.kept.end(), 0u));

  // A camera inside the tile's ball sees it from any angle.
  const AngleRange inside = AngleRangeOverBall(tile, Eigen::Vector3d(0.01, 0, 0), eye);
  EXPECT_EQ(inside.min, 0.0);
  EXPECT_NEAR(inside.max, kSelectionPi, 1e-15);

  // Every view behind the tile (beyond 90 degrees everywhere): one is kept, for the fallback.
  const std::vector<LogWeightRange> behind(5, {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
  EXPECT_EQ(SelectViews(behind, 0.0).kept.size(), 1u);
  EXPECT_TRUE(SelectViews({}, 0.1).kept.empty());
}

TEST(ViewSelection, BuehlersKNearestAreAmongTheCandidatesAtEveryPoint) {
  std::mt19937_64 random(17);
  for (int trial = 0; trial < 200; ++trial) {
    const Rig rig = RandomRig(random, 40, 0.01 + 0.05 * (trial % 5));
    std::vector<AngleRange> angles;
    for (const Eigen::Vector3d& c : rig.cameras) angles.push_back(AngleRangeOverBall(rig.tile, c, rig.eye));
    for (const int k : {1, 4, 8}) {
      const std::vector<uint32_t> candidates = KNearestCandidates(angles, k);
      EXPECT_LT(candidates.size(), angles.size()) << "a small tile rules views out";
      for (const Eigen::Vector3d& p : PointsOf(rig.tile, random, 20)) {
        std::vector<std::pair<double, uint32_t>> by_angle;
        for (uint32_t i = 0; i < rig.cameras.size(); ++i) by_angle.push_back({TrueAngle(p, rig.cameras[i], rig.eye), i});
        std::sort(by_angle.begin(), by_angle.end());
        for (int j = 0; j < k; ++j) {
          EXPECT_TRUE(std::binary_search(candidates.begin(), candidates.end(), by_angle[static_cast<size_t>(j)].second))
              << "trial " << trial << " k " << k;
        }
      }
    }
  }
}

TEST(ViewSelection, OneMinusCosineOfAngleKeepsItsDigitsNearZero) {
  for (const double theta : {1e-9, 1e-6, 1e-3, 0.5, 2.0, kSelectionPi}) {
    const long double s = std::sin(static_cast<long double>(theta) / 2);
    const long double expected = 2 * s * s;  // long double: 1 - cos(1e-9) = 5e-19 is beyond double's 1 - c
    EXPECT_NEAR(OneMinusCosineOfAngle(theta), static_cast<double>(expected), 4e-16 * static_cast<double>(expected)) << theta;
  }
  // What it replaces: 1 - cos in double loses every digit at 1e-9.
  EXPECT_EQ(1.0 - std::cos(1e-9), 0.0);
}

}  // namespace
}  // namespace ulr
