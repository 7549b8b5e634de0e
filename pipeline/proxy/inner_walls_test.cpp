#include "pipeline/proxy/inner_walls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "io/geometry/mesh_topology.h"
#include "tests/mesh_checks.h"
#include "tests/uv_sphere.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

// The lower half of a unit sphere, as fine as a Poisson proxy: a bowl's outer wall, open
// at z = 0.
TriangleMesh OuterWallOfABowl() {
  const TriangleMesh bowl = testkit::UvSphere(Vector3d::Zero(), 1.0, 64, 96, 32);
  return KeepFaces(bowl, std::vector<bool>(bowl.faces.size(), true));  // without the unused vertices
}

// Points on the sphere of `radius` below z = `top`, seen from `cameras`.
std::vector<SeenPoint> PointsOnTheBowl(double radius, const std::vector<Vector3d>& cameras, int count, uint64_t seed,
                                       double top = -0.1) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> gauss;
  std::vector<SeenPoint> points;
  while (static_cast<int>(points.size()) < count) {
    Vector3d d(gauss(engine), gauss(engine), gauss(engine));
    d.normalize();
    if (d.z() > top) continue;
    points.push_back({radius * d, cameras});
  }
  return points;
}

// Cameras above the opening, looking in: they see the inner wall through it.
const std::vector<Vector3d> kLookingIn = {{0.3, 0.0, 3.0}, {-0.2, 0.3, 3.0}, {0.0, -0.4, 3.0}};
// Cameras below, in front of the outer wall.
const std::vector<Vector3d> kBelow = {{0.3, 0.0, -3.0}, {-0.2, 0.3, -3.0}, {0.0, -0.4, -3.0}};

TEST(InnerWalls, AShellSeenThroughItsOpeningGetsItsInnerWall) {
  TriangleMesh mesh = OuterWallOfABowl();
  const size_t outer_vertices = mesh.vertices.size();
  std::vector<SeenPoint> points = PointsOnTheBowl(0.95, kLookingIn, 300, 1);  // a wall 0.05 thick
  const std::vector<SeenPoint> outside = PointsOnTheBowl(1.0, kBelow, 600, 2);
  points.insert(points.end(), outside.begin(), outside.end());

  const InnerWallReport report = AddInnerWalls(mesh, points);
  ASSERT_TRUE(report.skipped.empty()) << report.skipped;
  EXPECT_EQ(report.points_behind, 300u) << "every inner point, none of the outer ones";
  EXPECT_EQ(report.components, 1u);
  EXPECT_EQ(report.rims, 1u);
  EXPECT_NEAR(report.median_thickness, 0.05, 0.002);
  EXPECT_EQ(report.faces_cut, 0u) << "no free-space test given";
  EXPECT_TRUE(BoundaryLoops(mesh).empty()) << "the rim joins the two walls";
  EXPECT_EQ(testkit::UnpairedEdges(mesh), 0u) << "closed and consistently oriented";
  ASSERT_EQ(mesh.vertices.size(), 2 * outer_vertices);
  for (size_t v = outer_vertices; v < mesh.vertices.size(); ++v) {
    ASSERT_NEAR(mesh.vertices[v].norm(), 0.95, 0.003) << "inner vertex " << v;
  }
  // The inner wall faces the cavity: its normals point towards the centre.
  const std::vector<Vector3d> normals = VertexNormals(mesh);
  for (size_t v = outer_vertices; v < mesh.vertices.size(); ++v) {
    if (mesh.vertices[v].z() >= -0.2) continue;  // near the rim the strip's faces pull normals round
    ASSERT_LT(normals[v].dot(mesh.vertices[v]), 0.0) << "inner vertex " << v;
  }
  EXPECT_NE(report.Describe().find("300 points seen behind"), std::string::npos) << report.Describe();
}

TEST(InnerWalls, TheWallFollowsTheThicknessTheNearbyPointsMeasure) {
  // Thicker on the +x side than on the -x side.
  TriangleMesh mesh = OuterWallOfABowl();
  const size_t outer_vertices = mesh.vertices.size();
  std::vector<SeenPoint> points;
  for (const SeenPoint& p : PointsOnTheBowl(1.0, kLookingIn, 600, 3)) {
    const double thickness = p.xyz.x() > 0 ? 0.07 : 0.03;
    points.push_back({(1.0 - thickness) * p.xyz, p.seen_from});
  }
  AddInnerWalls(mesh, points);
  ASSERT_EQ(mesh.vertices.size(), 2 * outer_vertices);
  for (size_t v = outer_vertices; v < mesh.vertices.size(); ++v) {
    const Vector3d& p = mesh.vertices[v];
    if (std::abs(p.x()) < 0.3) continue;  // the neighbourhood straddles the step
    ASSERT_NEAR(p.norm(), p.x() > 0 ? 0.93 : 0.97, 0.005) << "inner vertex at " << p.transpose();
  }
}

TEST(InnerWalls, RimsAreCutBackThroughFreeSpaceBeforeTheWallJoins) {
  TriangleMesh mesh = OuterWallOfABowl();
  // Free space: a band at the rim (the lid's remains) and a patch at the bottom that
  // touches no rim (a stray flag inside the surface, which must stay).
  const CentroidTest free_space = [](const TriangleMesh& centroids) {
    std::vector<bool> flags;
    for (const Vector3d& c : centroids.vertices) flags.push_back(c.z() > -0.15 || c.z() < -0.995);
    return flags;
  };
  const InnerWallReport report = AddInnerWalls(mesh, PointsOnTheBowl(0.95, kLookingIn, 300, 4), free_space);
  ASSERT_TRUE(report.skipped.empty()) << report.skipped;
  EXPECT_GT(report.faces_cut, 0u);
  EXPECT_TRUE(BoundaryLoops(mesh).empty());
  EXPECT_EQ(testkit::UnpairedEdges(mesh), 0u);
  double highest = -1.0, lowest = 0.0;
  for (const Vector3d& v : mesh.vertices) {
    highest = std::max(highest, v.z());
    lowest = std::min(lowest, v.z());
  }
  EXPECT_LT(highest, -0.1) << "the band at the rim is gone";
  EXPECT_LT(lowest, -0.999) << "the patch at the bottom stays";
}

TEST(InnerWalls, SolidsAndClosedMeshesAreLeftAsTheyAre) {
  // Points behind the sheet but seen from in front of it (below z = -0.5, where the
  // cameras below see the outer wall): through a solid no camera sees that, so they
  // are stray matches, not a wall.
  TriangleMesh mesh = OuterWallOfABowl();
  const TriangleMesh before = mesh;
  const InnerWallReport stray = AddInnerWalls(mesh, PointsOnTheBowl(0.95, kBelow, 300, 5, -0.5));
  EXPECT_EQ(stray.points_behind, 0u);
  EXPECT_FALSE(stray.skipped.empty());
  EXPECT_EQ(mesh.faces, before.faces);
  EXPECT_EQ(mesh.vertices, before.vertices);

  // A handful of true inner points among many outer ones is not enough evidence.
  std::vector<SeenPoint> few = PointsOnTheBowl(0.95, kLookingIn, 10, 6);
  const std::vector<SeenPoint> outer = PointsOnTheBowl(1.0, kBelow, 600, 7);
  few.insert(few.end(), outer.begin(), outer.end());
  EXPECT_NE(AddInnerWalls(mesh, few).skipped.find("too few"), std::string::npos);
  EXPECT_EQ(mesh.faces, before.faces);

  TriangleMesh sphere = testkit::UvSphere(Vector3d::Zero(), 1.0, 32, 48);
  const size_t faces = sphere.faces.size();
  EXPECT_EQ(AddInnerWalls(sphere, PointsOnTheBowl(0.95, kLookingIn, 300, 8)).skipped, "the proxy is closed");
  EXPECT_EQ(sphere.faces.size(), faces);
  EXPECT_EQ(AddInnerWalls(mesh, {}).skipped, "no mesh or no points");
}

}  // namespace
}  // namespace ulr
