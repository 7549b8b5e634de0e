#include "pipeline/colmap/poisson_proxy.h"

#include <gtest/gtest.h>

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
  const InsideTest left_of_one = [](const std::vector<Vector3d>& points) {
    std::vector<bool> flags;
    for (const Vector3d& p : points) flags.push_back(p.x() < 1.0);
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
  const TriangleMesh none = KeepFacesInside(TwoTriangles(), [](const std::vector<Vector3d>& points) {
    return std::vector<bool>(points.size(), false);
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
