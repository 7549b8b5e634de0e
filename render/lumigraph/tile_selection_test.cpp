#include "render/lumigraph/tile_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "render/gl/projection.h"
#include "render/lumigraph/blend_weights.h"

namespace ulr {
namespace {

constexpr double kTileTestInfinity = std::numeric_limits<double>::infinity();

Eigen::Vector3d RandomUnit(std::mt19937_64& random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
}

Eigen::Vector3d PointInBall(const TileBall& ball, std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return ball.center + ball.radius * std::cbrt(unit(random)) * RandomUnit(random);
}

bool SeesPoint(const SelectionView& v, const Eigen::Vector3d& p) {
  const Eigen::Vector3d x = v.cam_from_frame * p;
  if (!(x.z() > 0.0)) return false;
  const Eigen::Vector2d pixel = v.camera.Project(x);
  return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() <= v.camera.width && pixel.y() <= v.camera.height;
}

// Cameras round an object of radius 1 at the origin, looking at points near it with a
// field of view narrow enough that many of them see only part of it.
std::vector<SelectionView> RingOfViews(std::mt19937_64& random, int count) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<SelectionView> views;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d direction = RandomUnit(random);
    direction.z() = std::abs(direction.z());
    const Eigen::Vector3d center = (3.0 + unit(random)) * direction.normalized();
    const Eigen::Vector3d target = 0.6 * RandomUnit(random);
    const double focal = 200.0 + 600.0 * unit(random);
    views.push_back({{320, 240, focal, focal, 160.0, 120.0}, LookAt(center, target, Eigen::Vector3d::UnitZ()), center});
  }
  return views;
}

TEST(TileSelection, TileBallsHoldEveryDrawnPixel) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const PinholeCamera camera{203, 151, 180.0, 175.0, 101.0, 77.0};
  const Rigid3 cam_from_frame = LookAt({2.5, -3.0, 1.5}, {0.1, 0.2, -0.1}, Eigen::Vector3d::UnitZ());
  const Eigen::Matrix4d clip = ClipFromCamera(camera, 1.0, 8.0) * cam_from_frame.Matrix();
  // Depth with holes, smooth patches and jumps (an object edge in front of another).
  std::vector<float> depth(static_cast<size_t>(camera.width) * camera.height);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const bool hole = (x / 23 + y / 17) % 5 == 0;
      const double smooth = 0.6 + 0.2 * std::sin(0.05 * x) * std::cos(0.07 * y);
      depth[static_cast<size_t>(y) * camera.width + x] =
          hole ? 1.0f : static_cast<float>(x % 41 < 5 ? 0.95 * unit(random) : smooth);
    }
  }
  const int tile = 16;
  const std::vector<TileBall> balls = TileBalls(depth, camera.width, camera.height, tile, clip.inverse());
  const int tiles_x = (camera.width + tile - 1) / tile;
  ASSERT_EQ(balls.size(), static_cast<size_t>(tiles_x) * ((camera.height + tile - 1) / tile));
  size_t checked = 0;
  std::vector<bool> drawn(balls.size(), false);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const float d = depth[static_cast<size_t>(y) * camera.width + x];
      if (!(d < 1.0f)) continue;
      const size_t t = static_cast<size_t>(y / tile) * tiles_x + static_cast<size_t>(x / tile);
      drawn[t] = true;
      // The point a fragment at this pixel's centre stands for.
      const Eigen::Vector4d ndc(2.0 * (x + 0.5) / camera.width - 1.0, 2.0 * (y + 0.5) / camera.height - 1.0,
                                2.0 * d - 1.0, 1.0);
      const Eigen::Vector4d h = clip.inverse() * ndc;
      const Eigen::Vector3d p = h.head<3>() / h.w();
      ASSERT_GE(balls[t].radius, 0.0);
      EXPECT_LE((p - balls[t].center).norm(), balls[t].radius * (1.0 + 1e-9)) << x << "," << y;
      ++checked;
    }
  }
  for (size_t t = 0; t < balls.size(); ++t) {
    if (!drawn[t]) {
      EXPECT_LT(balls[t].radius, 0.0) << "tile " << t << " has nothing drawn";
    }
  }
  EXPECT_GT(checked, 20000u);
}

TEST(TileSelection, ABallOutsideAViewHasNoPointItSees) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<SelectionView> views = RingOfViews(random, 40);
  int outside = 0, inside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const TileBall ball{1.5 * RandomUnit(random), std::pow(10.0, -3.0 + 3.0 * unit(random))};
    for (const SelectionView& v : views) {
      const bool out = BallOutsideView(ball, v.camera, v.cam_from_frame);
      if (SeesPoint(v, ball.center)) {
        EXPECT_FALSE(out);
      }
      if (!out) {
        ++inside;
        continue;
      }
      ++outside;
      for (int k = 0; k < 30; ++k) ASSERT_FALSE(SeesPoint(v, PointInBall(ball, random)));
    }
  }
  EXPECT_GT(outside, 10000);
  EXPECT_GT(inside, 10000);
}

// Brute force over points of random tiles: what a view truly weighs there (0 where it
// cannot see the point), against what the tile's list promises.
TEST(TileSelection, TheListsBoundEveryPointsDroppedWeightAndHoldBuehlersNearest) {
  std::mt19937_64 random(19);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  size_t dropped_views = 0, points = 0, all_kept_see = 0, buehler_exact = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const std::vector<SelectionView> views = RingOfViews(random, 48);
    const Eigen::Vector3d eye = (3.0 + unit(random)) * RandomUnit(random);
    const double alpha = trial % 2 ? 13.0 : 120.0;
    std::vector<TileBall> balls;
    for (int t = 0; t < 6; ++t) balls.push_back({RandomUnit(random), std::pow(10.0, -2.5 + 2.0 * unit(random))});
    for (const double budget : {0.0, 0.01, 0.2}) {
      TileSelectionSettings settings;
      settings.alpha = alpha;
      settings.max_dropped_share = budget;
      TileViewLists improved, buehler;
      SelectTileViews(balls, 6, 1, views, eye, settings, improved);
      settings.buehler = true;
      SelectTileViews(balls, 6, 1, views, eye, settings, buehler);
      EXPECT_LE(improved.max_share_bound, budget);
      for (size_t t = 0; t < balls.size(); ++t) {
        const TileList& list = improved.tiles[t];
        std::vector<bool> kept(views.size(), false), candidate(views.size(), false);
        for (uint32_t j = 0; j < list.count; ++j) kept[improved.views[list.first + j]] = true;
        for (uint32_t j = 0; j < buehler.tiles[t].count; ++j) candidate[buehler.views[buehler.tiles[t].first + j]] = true;
        dropped_views += views.size() - list.count;
        for (int sample = 0; sample < 25; ++sample) {
          const Eigen::Vector3d p = PointInBall(balls[t], random);
          double top = -kTileTestInfinity;
          std::vector<double> logs(views.size(), -kTileTestInfinity);
          std::vector<std::pair<double, uint32_t>> angles;  // Buehler's penalties of the views that see p
          for (uint32_t i = 0; i < views.size(); ++i) {
            if (!SeesPoint(views[i], p)) continue;
            const Eigen::Vector3d u = (views[i].center - p).normalized(), v = (eye - p).normalized();
            logs[i] = static_cast<double>(LogImprovedWeightReference(
                static_cast<long double>(OneMinusCosine(u, v)), static_cast<long double>(alpha)));
            top = std::max(top, logs[i]);
            angles.push_back({std::atan2(u.cross(v).norm(), u.dot(v)), i});
          }
          ++points;
          // Improved: the dropped weight at p within the tile's promise (what a pixel
          // checks its own kept weight against), and where every kept view sees p, the
          // dropped share within the budget.
          if (std::isfinite(top)) {
            double dropped = 0.0, all = 0.0;
            bool kept_all_see = true;
            for (uint32_t i = 0; i < views.size(); ++i) {
              const double e = std::isfinite(logs[i]) ? std::exp(logs[i] - top) : 0.0;
              all += e;
              if (!kept[i]) dropped += e;
              if (kept[i] && !SeesPoint(views[i], p)) kept_all_see = false;
            }
            if (dropped > 0.0) {
              EXPECT_LE(std::log(dropped) + top, list.log_dropped_weight + 1e-5 * (1.0 + std::abs(top)));
            }
            // What a pixel that stops at entry j leaves out: the entries from j on and the
            // dropped views, never more than the entry's log_rest.
            double rest = dropped;
            for (uint32_t j = list.count; j-- > 0;) {
              const uint32_t i = improved.views[list.first + j];
              rest += std::isfinite(logs[i]) ? std::exp(logs[i] - top) : 0.0;
              if (rest > 0.0) {
                EXPECT_LE(std::log(rest) + top, improved.log_rest[list.first + j] + 1e-5 * (1.0 + std::abs(top)));
              }
            }
            if (budget > 0.0) {  // heaviest first, so the rest shrinks along the list
              for (uint32_t j = 1; j < list.count; ++j) {
                EXPECT_LE(improved.log_rest[list.first + j], improved.log_rest[list.first + j - 1]);
              }
            }
            if (kept_all_see) {
              EXPECT_LE(dropped / all, budget * (1.0 + 1e-6) + 1e-12) << "trial " << trial;
              ++all_kept_see;
            }
          }
          // Buehler: a dropped view that sees p is no nearer than the tile says; so where
          // the k nearest of the listed views that see p are nearer than that (the
          // pixel's check), they are the k nearest of all.
          std::sort(angles.begin(), angles.end());
          std::vector<double> listed;
          for (const auto& [angle, i] : angles) {
            if (candidate[i]) {
              listed.push_back(angle);
            } else {
              EXPECT_GE(angle, buehler.tiles[t].min_dropped_angle - 1e-6) << "trial " << trial;
            }
          }
          const size_t k = static_cast<size_t>(settings.k);
          if (listed.size() >= k && listed[k - 1] <= buehler.tiles[t].min_dropped_angle) {
            ++buehler_exact;
            for (size_t j = 0; j < k; ++j) EXPECT_TRUE(candidate[angles[j].second]) << "trial " << trial;
          }
        }
      }
    }
  }
  EXPECT_GT(dropped_views, 20000u);
  EXPECT_GT(points, 50000u);
  // Not vacuous: most points take the lists' word for it.
  EXPECT_GT(all_kept_see, points / 3);
  EXPECT_GT(buehler_exact, points / 3);
  std::cout << points << " points: every kept view sees " << all_kept_see << ", Buehler's list holds the k nearest at "
            << buehler_exact << "\n";
}

}  // namespace
}  // namespace ulr
