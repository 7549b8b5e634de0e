#include "pipeline/colmap/poisson_proxy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "pipeline/progress.h"
#include "tests/have_colmap.h"
#include "tests/temp_dir.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

// Two triangles side by side; the one right of x = 1 is outside.
TriangleMesh TwoTriangles() {
  TriangleMesh mesh;
  mesh.vertices = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(2, 0, 0), Vector3d(2, 1, 0)};
  mesh.colors = {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}, {5, 5, 5}};
  mesh.faces = {{0, 1, 2}, {1, 3, 4}};
  return mesh;
}

TEST(PoissonProxy, KeepFacesInsideDropsFacesAndTheirUnusedVertices) {
  const InsideTest left_of_one = [](const TriangleMesh& centroids) {
    std::vector<bool> flags;
    for (const Vector3d& p : centroids.vertices) flags.push_back(p.x() < 1.0);
    EXPECT_EQ(centroids.normals.size(), centroids.vertices.size());
    for (const Vector3d& n : centroids.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    return flags;
  };
  const TriangleMesh kept = KeepFacesInside(TwoTriangles(), left_of_one);
  ASSERT_EQ(kept.faces.size(), 1u);
  ASSERT_EQ(kept.vertices.size(), 3u);
  ASSERT_EQ(kept.colors.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(kept.vertices[kept.faces[0][k]], TwoTriangles().vertices[k]);
    EXPECT_EQ(kept.colors[kept.faces[0][k]][0], k + 1);  // colours follow their vertices
  }
  const TriangleMesh none = KeepFacesInside(TwoTriangles(), [](const TriangleMesh& centroids) {
    return std::vector<bool>(centroids.vertices.size(), false);
  });
  EXPECT_TRUE(none.faces.empty());
  EXPECT_TRUE(none.vertices.empty());
}

TEST(PoissonProxy, PointCoverageCountsPointsNearAVertex) {
  TriangleMesh points;
  points.vertices = {Vector3d(0.01, 0, 0), Vector3d(2, 1.02, 0), Vector3d(5, 5, 5), Vector3d(-3, 0, 0)};
  EXPECT_DOUBLE_EQ(PointCoverage(points, TwoTriangles(), 0.05), 0.5);
  EXPECT_DOUBLE_EQ(PointCoverage(points, TwoTriangles(), 0.005), 0.0);
}

}  // namespace
}  // namespace ulr

namespace ulr {
namespace {

// Oriented points on a sphere of `radius`: what Poisson meshes into a closed surface.
TriangleMesh SpherePoints(double radius) {
  TriangleMesh cloud;
  for (int i = 0; i < 1500; ++i) {
    // A Fibonacci sphere: evenly spread, deterministic.
    const double z = 1.0 - 2.0 * (i + 0.5) / 1500, r = std::sqrt(1.0 - z * z), phi = 2.39996322972865332 * i;
    const Vector3d n(r * std::cos(phi), r * std::sin(phi), z);
    cloud.vertices.push_back(radius * n);
    cloud.normals.push_back(n);
    cloud.colors.push_back({128, 128, 128});
  }
  return cloud;
}

// Earlier meshes in the workspace stand only for the same points: a mask fixed in
// place leaves the stage's stamp as it was but changes the points.
TEST(PoissonMeshing, EarlierMeshesAreReusedOnlyForTheSamePoints) {
  if (!testkit::HaveColmap()) GTEST_SKIP() << "colmap is not installed";
  Progress::SetQuiet(true);
  testkit::TempDir tmp;
  const ColmapInstallation colmap = FindColmap();
  const TriangleMesh sphere = SpherePoints(1.0);
  const PoissonProxy first = MeshWithPoisson(colmap, sphere, sphere, {}, tmp.path(), "2", true);
  EXPECT_TRUE(first.ran);
  const PoissonProxy again = MeshWithPoisson(colmap, sphere, sphere, {}, tmp.path(), "2", true);
  EXPECT_FALSE(again.ran) << "the same points: the meshes on disk stand";
  EXPECT_EQ(again.mesh.vertices.size(), first.mesh.vertices.size());
  const TriangleMesh larger = SpherePoints(1.2);
  const PoissonProxy changed = MeshWithPoisson(colmap, larger, larger, {}, tmp.path(), "2", true);
  EXPECT_TRUE(changed.ran) << "other points: meshed again";
  EXPECT_GT(BoundingBox(changed.mesh).max.x(), 1.1);
}

}  // namespace
}  // namespace ulr
