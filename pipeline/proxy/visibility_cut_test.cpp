#include "pipeline/proxy/visibility_cut.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "io/geometry/mesh_topology.h"
#include "pipeline/eval/depth_agreement.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

// Directions spread evenly over the sphere (a Fibonacci lattice).
std::vector<Vector3d> SphereDirections(int n) {
  std::vector<Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    out.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

// The distance along the unit `direction` from `origin` to the first face of `mesh` it
// hits, or infinity.
double FirstHit(const TriangleMesh& mesh, const Vector3d& origin, const Vector3d& direction) {
  return MeshRayCaster(mesh).FirstHit(origin, direction.normalized()).distance;
}

// A unit sphere's points with no points above z = 0.6 (a polished cap: no SIFT points
// there), seen from cameras at distance 4 that face them (on a sphere, facing is seeing).
VisibilityCutInputs SphereWithoutCap(const std::vector<Vector3d>& cameras, double cap_from = 0.6) {
  VisibilityCutInputs in;
  for (const Vector3d& p : SphereDirections(1500)) {
    if (p.z() > cap_from) continue;
    SeenPoint& seen = in.points.emplace_back();
    seen.xyz = p;
    for (const Vector3d& c : cameras) {
      if (p.dot(c - p) > 0.05) seen.seen_from.push_back(c);
    }
  }
  return in;
}

std::vector<Vector3d> CamerasAround(double distance, int n) {
  std::vector<Vector3d> cameras;
  for (const Vector3d& d : SphereDirections(n)) cameras.push_back(distance * d);
  return cameras;
}

TEST(VisibilityCut, ClosesACapThatHasNoPoints) {
  const VisibilityCutInputs in = SphereWithoutCap(CamerasAround(4.0, 40));
  const VisibilityCut cut = CutByVisibility(in);
  ASSERT_GT(cut.mesh.faces.size(), 1000u) << cut.Describe();
  EXPECT_TRUE(BoundaryLoops(cut.mesh).empty()) << "the surface has openings: " << cut.Describe();
  // Every direction from the centre meets the surface once, near the sphere where there
  // were points and at the cap's chord (z = 0.6) or above where there were none.
  for (const Vector3d& d : SphereDirections(200)) {
    const double hit = FirstHit(cut.mesh, Vector3d::Zero(), d);
    ASSERT_TRUE(std::isfinite(hit)) << "a hole towards " << d.transpose();
    if (d.z() < 0.5) {
      EXPECT_NEAR(hit, 1.0, 0.03) << d.transpose();
    } else {
      EXPECT_GE(hit * d.z(), std::min(d.z(), 0.6) - 0.03) << d.transpose();
      EXPECT_LE(hit, 1.03) << d.transpose();
    }
  }
}

TEST(VisibilityCut, PointsInFreeSpaceDoNotMakeSurface) {
  const std::vector<Vector3d> cameras = CamerasAround(4.0, 100);
  VisibilityCutInputs in = SphereWithoutCap(cameras);
  // Stray matches scattered in front of the sphere, each seen by 3 cameras, where the
  // rays to the surface behind them cross.
  const Vector3d stray_centre(0.0, -1.5, 0.0);
  std::mt19937 random(7);
  std::normal_distribution<double> jitter(0.0, 0.15);
  for (int i = 0; i < 12; ++i) {
    SeenPoint& seen = in.points.emplace_back();
    seen.xyz = stray_centre + Vector3d(jitter(random), jitter(random), jitter(random));
    for (size_t k = 0; k < 3; ++k) seen.seen_from.push_back(cameras[5 + 31 * k]);
  }
  const VisibilityCut cut = CutByVisibility(in);
  for (const auto& f : cut.mesh.faces) {
    for (const uint32_t v : f) {
      ASSERT_LT(cut.mesh.vertices[v].norm(), 1.05) << "a face on the stray points";
    }
  }
  EXPECT_TRUE(BoundaryLoops(cut.mesh).empty());
}

// An open tube, a shell like a collar: radius 1 outside, 0.96 inside (a wall 4% of the
// radius thick), 1 high, open at both ends. Its inner wall is seen through the openings.
constexpr double kOuter = 1.0, kInner = 0.96, kHalfHeight = 0.5;

bool TubeWallSees(const Vector3d& p, bool inner, const Vector3d& c) {
  const Vector3d radial = Vector3d(p.x(), p.y(), 0.0).normalized();
  if (!inner) return radial.dot(c - p) > 0.05;
  if (-radial.dot(c - p) <= 0.05 || std::abs(c.z()) <= kHalfHeight) return false;
  // Through the opening at the camera's end: the segment crosses its plane inside the wall.
  const double end = c.z() > 0 ? kHalfHeight : -kHalfHeight;
  const double t = (end - p.z()) / (c.z() - p.z());
  const Vector3d crossing = p + t * (c - p);
  return std::hypot(crossing.x(), crossing.y()) < kInner;
}

VisibilityCutInputs Tube(const std::vector<Vector3d>& cameras) {
  VisibilityCutInputs in;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const bool inner = i % 2 == 1;
    const double phi = 2.0 * std::numbers::pi * unit(random), z = kHalfHeight * (2.0 * unit(random) - 1.0);
    const double r = inner ? kInner : kOuter;
    SeenPoint seen;
    seen.xyz = Vector3d(r * std::cos(phi), r * std::sin(phi), z);
    for (const Vector3d& c : cameras) {
      if (TubeWallSees(seen.xyz, inner, c)) seen.seen_from.push_back(c);
    }
    if (seen.seen_from.size() >= 2) in.points.push_back(seen);
  }
  return in;
}

TEST(VisibilityCut, KeepsBothWallsOfAThinShellAndItsHollowEmpty) {
  const VisibilityCutInputs in = Tube(CamerasAround(4.0, 60));
  size_t inner_points = 0;
  for (const SeenPoint& p : in.points) inner_points += std::hypot(p.xyz.x(), p.xyz.y()) < 0.98;
  ASSERT_GT(inner_points, 300u) << "the test's cameras must see the inner wall";
  const VisibilityCut cut = CutByVisibility(in);
  // From the axis, outwards at mid height: the inner wall first (the hollow is empty),
  // and beyond it the outer wall (the wall has two sides, not one sheet between).
  for (int k = 0; k < 24; ++k) {
    const double phi = 2.0 * std::numbers::pi * (k + 0.5) / 24;
    for (const double z : {-0.25, 0.0, 0.25}) {
      const Vector3d d(std::cos(phi), std::sin(phi), 0.0);
      const double inner = FirstHit(cut.mesh, Vector3d(0, 0, z), d);
      EXPECT_NEAR(inner, kInner, 0.015) << "phi " << phi << " z " << z;
      const double outer = FirstHit(cut.mesh, Vector3d(0, 0, z) + (inner + 1e-6) * d, d);
      EXPECT_NEAR(inner + outer, kOuter, 0.015) << "phi " << phi << " z " << z;
      // Nothing beyond the outer wall.
      EXPECT_FALSE(std::isfinite(FirstHit(cut.mesh, Vector3d(0, 0, z) + (kOuter + 0.02) * d, d)));
    }
  }
}

TEST(VisibilityCut, ARegionTestCarvesWhatNoRayCrossed) {
  // The sphere's cap again, with a region test that says the space above z = 0.3 is
  // outside (a silhouette would): the surface follows it there instead of the chord.
  VisibilityCutInputs in = SphereWithoutCap(CamerasAround(4.0, 40));
  in.region = [](const std::vector<Vector3d>& points) {
    std::vector<SpaceEvidence> out;
    for (const Vector3d& p : points) {
      out.push_back(p.z() > 0.3 ? SpaceEvidence::kOutside : p.norm() < 1.0 ? SpaceEvidence::kInside : SpaceEvidence::kUnknown);
    }
    return out;
  };
  const VisibilityCut cut = CutByVisibility(in);
  const double up = FirstHit(cut.mesh, Vector3d::Zero(), Vector3d::UnitZ());
  EXPECT_LT(up, 0.45) << cut.Describe();
  EXPECT_GT(up, 0.0);
}

TEST(VisibilityCut, RefusesTooFewOrFlatPointsAndBadOptions) {
  VisibilityCutInputs in;
  for (int i = 0; i < 3; ++i) in.points.push_back(SeenPoint{Vector3d(i, 0, 0), {Vector3d(0, 0, 5)}});
  EXPECT_THROW(CutByVisibility(in), Error);
  VisibilityCutInputs flat;
  for (int i = 0; i < 20; ++i) flat.points.push_back(SeenPoint{Vector3d(i % 5, i / 5, 0), {}});
  EXPECT_THROW(CutByVisibility(flat), Error);
  VisibilityCutOptions bad;
  bad.sigma = std::nan("");
  EXPECT_THROW(bad.Check(), Error);
  bad = {};
  bad.ray_weight = 0;
  EXPECT_THROW(bad.Check(), Error);
}

TEST(TaubinSmooth, TakesOutJitterWithoutShrinking) {
  // A sphere's surface through jittered points: smoothing brings the radii together
  // and keeps their mean.
  VisibilityCutInputs in = SphereWithoutCap(CamerasAround(4.0, 40), 2.0);
  VisibilityCutOptions options;
  options.smoothing_rounds = 0;
  TriangleMesh mesh = CutByVisibility(in, options).mesh;
  std::mt19937 random(5);
  std::normal_distribution<double> jitter(0.0, 0.01);
  for (Vector3d& v : mesh.vertices) v *= 1.0 + jitter(random);
  const auto spread = [&](double* mean) {
    double sum = 0, sum2 = 0;
    for (const Vector3d& v : mesh.vertices) {
      sum += v.norm();
      sum2 += v.squaredNorm();
    }
    *mean = sum / static_cast<double>(mesh.vertices.size());
    return std::sqrt(sum2 / static_cast<double>(mesh.vertices.size()) - *mean * *mean);
  };
  double before_mean = 0, after_mean = 0;
  const double before = spread(&before_mean);
  TaubinSmooth(mesh, 6);
  const double after = spread(&after_mean);
  EXPECT_LT(after, 0.6 * before);
  EXPECT_NEAR(after_mean, before_mean, 0.01);
}

}  // namespace
}  // namespace ulr
