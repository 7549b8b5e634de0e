#include "io/geometry/surface_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/core/error.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

// A w x w square in the plane z = height, as a grid of 2 n^2 triangles.
TriangleMesh Square(double width, double height, int n) {
  TriangleMesh mesh;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(width * i / n, width * j / n, height);
  const auto at = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

// Random triangles in the unit cube: a soup with slivers, no structure to exploit.
TriangleMesh Soup(int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TriangleMesh mesh;
  for (int f = 0; f < count; ++f) {
    const Vector3d centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) mesh.vertices.push_back(centre + 0.1 * Vector3d(u(rng), u(rng), u(rng)));
    const uint32_t base = static_cast<uint32_t>(3 * f);
    mesh.faces.push_back({base, base + 1, base + 2});
  }
  return mesh;
}

// The nearest point by brute force: a fine barycentric lattice over the triangle.
double LatticeDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  double best = INFINITY;
  constexpr int kSteps = 200;
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; i + j <= kSteps; ++j) {
      const Vector3d q = a + (b - a) * i / kSteps + (c - a) * j / kSteps;
      best = std::min(best, (q - p).norm());
    }
  return best;
}

TEST(SurfaceDistance, ClosestPointOnTriangleMatchesBruteForceInEveryRegion) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Vector3d a(0, 0, 0), b(1, 0, 0.2), c(0.3, 0.8, -0.1);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d p(u(rng), u(rng), u(rng));  // points beyond vertices, edges and the face
    const Vector3d q = ClosestPointOnTriangle(p, a, b, c);
    // q is on the triangle: its barycentric coordinates are in [0, 1].
    Eigen::Matrix<double, 3, 2> basis;
    basis << b - a, c - a;
    const Eigen::Vector2d w = basis.colPivHouseholderQr().solve(q - a);
    EXPECT_NEAR((basis * w + a - q).norm(), 0.0, 1e-12);
    EXPECT_GE(w.minCoeff(), -1e-12);
    EXPECT_LE(w.sum(), 1 + 1e-12);
    // and no lattice point is nearer (the lattice is 1/200 of an edge fine).
    EXPECT_LE((q - p).norm(), LatticeDistance(p, a, b, c) + 1e-12);
    EXPECT_GE((q - p).norm(), LatticeDistance(p, a, b, c) - 0.01);
  }
}

TEST(SurfaceDistance, DegenerateTrianglesGiveFiniteAnswers) {
  const Vector3d p(0.5, 1.0, 0.0);
  // Collinear: the nearest point of the segment.
  const Vector3d q = ClosestPointOnTriangle(p, Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(2, 0, 0));
  EXPECT_TRUE(q.allFinite());
  EXPECT_NEAR((q - Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-12);
  // All three corners at one point.
  const Vector3d r = ClosestPointOnTriangle(p, Vector3d(1, 1, 1), Vector3d(1, 1, 1), Vector3d(1, 1, 1));
  EXPECT_EQ(r, Vector3d(1, 1, 1));
}

TEST(SurfaceDistance, GridQueryEqualsBruteForceNearAndFar) {
  std::mt19937_64 rng(3);
  const TriangleMesh soup = Soup(500, rng);
  const SurfaceDistance distance(soup);
  std::uniform_real_distribution<double> near(-0.2, 1.2), far(-20.0, 20.0);
  for (int trial = 0; trial < 400; ++trial) {
    const Vector3d p = trial % 4 == 0 ? Vector3d(far(rng), far(rng), far(rng)) : Vector3d(near(rng), near(rng), near(rng));
    double brute = INFINITY;
    for (const auto& f : soup.faces) {
      brute = std::min(brute, (ClosestPointOnTriangle(p, soup.vertices[f[0]], soup.vertices[f[1]], soup.vertices[f[2]]) - p).norm());
    }
    EXPECT_NEAR(distance(p), brute, 1e-12) << "at " << p.transpose();
  }
}

TEST(SurfaceDistance, DistanceIsToTheFacesNotTheVertices) {
  // A coarse square (2 triangles): the middle of the face is 0.7 from every vertex,
  // but on the surface.
  const SurfaceDistance distance(Square(1.0, 0.0, 1));
  EXPECT_NEAR(distance(Vector3d(0.5, 0.4, 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(distance(Vector3d(0.5, 0.4, -0.3)), 0.3, 1e-15);
  EXPECT_NEAR(distance(Vector3d(1.3, 0.5, 0.4)), 0.5, 1e-15);  // beyond an edge
}

TEST(SurfaceDistance, SamplesFollowAreaAndRepeatForASeed) {
  TriangleMesh mesh;  // two triangles with areas 0.5 and 1.5
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {10, 0, 0}, {11, 0, 0}, {10, 3, 0}};
  mesh.faces = {{0, 1, 2}, {3, 4, 5}};
  const auto samples = SurfaceSamples(mesh, 20000, 5);
  int on_large = 0;
  for (const Vector3d& s : samples) {
    on_large += s.x() > 5;
    const bool in_small = s.x() >= 0 && s.y() >= 0 && s.x() + s.y() <= 1 + 1e-12;
    const bool in_large = s.x() >= 10 && s.y() >= 0 && 3 * (s.x() - 10) + s.y() <= 3 + 1e-12;
    ASSERT_TRUE(in_small || in_large) << s.transpose();
  }
  EXPECT_NEAR(on_large / 20000.0, 0.75, 0.015);
  EXPECT_EQ(SurfaceSamples(mesh, 100, 5), SurfaceSamples(mesh, 100, 5));
  EXPECT_NE(SurfaceSamples(mesh, 100, 5), SurfaceSamples(mesh, 100, 6));
}

TEST(SurfaceDistance, ChamferOfParallelSquaresIsTheirGap) {
  // Tessellated differently, so no vertex lies above another: the nearest-vertex
  // measure would be well above the gap, the surface one is exact.
  const ChamferDistance d = MeasureChamfer(Square(1.0, 0.0, 7), Square(1.0, 0.01, 12), 5000);
  EXPECT_NEAR(d.a_to_b, 0.01, 1e-12);
  EXPECT_NEAR(d.b_to_a, 0.01, 1e-12);
  EXPECT_NEAR(d.Symmetric(), 0.01, 1e-12);
  const ChamferDistance self = MeasureChamfer(Square(1.0, 0.0, 7), Square(1.0, 0.0, 7), 5000);
  EXPECT_LT(self.Symmetric(), 1e-15);
}

TEST(SurfaceDistance, ChamferSeesAMissingPart) {
  // B is half of A: points on A's missing half are far from B, B's are all on A.
  const ChamferDistance d = MeasureChamfer(Square(2.0, 0.0, 8), Square(1.0, 0.0, 4), 20000);
  EXPECT_LT(d.b_to_a, 1e-15);
  // Mean distance from the square [0,2]^2 to [0,1]^2: 3/4 of it is outside, by
  // 0.5 on average along one axis, more at the corner.
  EXPECT_GT(d.a_to_b, 0.3);
  EXPECT_GT(d.a_to_b_p90, 0.7);
}

TEST(SurfaceDistance, BadMeshesAreErrors) {
  TriangleMesh points;
  points.vertices = {{0, 0, 0}};
  EXPECT_THROW(SurfaceDistance{points}, Error);
  EXPECT_THROW(SurfaceSamples(points, 10), Error);
  TriangleMesh bad = Square(1.0, 0.0, 1);
  bad.faces[0][2] = 99;
  EXPECT_THROW(SurfaceDistance{bad}, Error);
  const SurfaceDistance distance(Square(1.0, 0.0, 1));
  EXPECT_THROW(distance(Vector3d(NAN, 0, 0)), Error);
}

}  // namespace
}  // namespace ulr
