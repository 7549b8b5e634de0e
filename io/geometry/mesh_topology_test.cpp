#include "io/geometry/mesh_topology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <iterator>
#include <map>
#include <set>
#include <numbers>

#include "tests/mesh_checks.h"
#include "tests/uv_sphere.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

using testkit::UnpairedEdges;
using testkit::UvSphere;
using testkit::UvSphereVertex;


TriangleMesh Merge(TriangleMesh a, const TriangleMesh& b) {
  const auto offset = static_cast<uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  return a;
}

// The faces around vertex `v` removed: a small hole.
TriangleMesh Punch(const TriangleMesh& mesh, uint32_t v) {
  std::vector<bool> keep(mesh.faces.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    keep[i] = f[0] != v && f[1] != v && f[2] != v;
  }
  return KeepFaces(mesh, keep);
}

TEST(MeshTopology, ASphereIsClosedAndOneComponent) {
  const TriangleMesh sphere = UvSphere(Vector3d::Zero(), 1.0, 16, 24);
  EXPECT_EQ(UnpairedEdges(sphere), 0u);
  const FaceComponents components = ConnectedComponents(sphere);
  ASSERT_EQ(components.area.size(), 1u);
  EXPECT_NEAR(components.area[0], 4 * std::numbers::pi, 0.2);  // a 16x24 polyhedron: 12.43
  EXPECT_TRUE(BoundaryLoops(sphere).empty());
}

TEST(MeshTopology, IslandsSmallAgainstTheLargestAreRemoved) {
  // The object, an island of 1% of its area floating above it, and one of 9% beside it.
  const TriangleMesh object = UvSphere(Vector3d::Zero(), 1.0, 16, 24);
  TriangleMesh mesh = Merge(Merge(UvSphere(Vector3d(0, 0, 3), 0.1, 8, 12), object),
                            UvSphere(Vector3d(3, 0, 0), 0.3, 8, 12));
  const FaceComponents components = ConnectedComponents(mesh);
  ASSERT_EQ(components.area.size(), 3u);
  EXPECT_GT(components.area[0], components.area[1]);  // largest first
  EXPECT_GT(components.area[1], components.area[2]);
  EXPECT_EQ(components.faces[0], object.faces.size());
  EXPECT_EQ(components.label.size(), mesh.faces.size());

  const TopologyReport report = CleanTopology(mesh);
  EXPECT_EQ(report.components_removed, 1u);
  EXPECT_EQ(report.faces_removed, 2u * 8 * 12 - 2 * 12);
  EXPECT_NEAR(report.area_removed_share, 0.01 / (1 + 0.01 + 0.09), 0.003);
  EXPECT_EQ(ConnectedComponents(mesh).area.size(), 2u);
  for (const Vector3d& v : mesh.vertices) EXPECT_LT(v.z(), 2.0) << "the floating island is gone";
  EXPECT_NE(report.Describe().find("1 island removed"), std::string::npos) << report.Describe();
}

TEST(MeshTopology, SmallHolesCloseAndOpeningsStay) {
  // A sphere as fine as a Poisson proxy, one vertex's faces removed.
  TriangleMesh punched = Punch(UvSphere(Vector3d::Zero(), 1.0, 128, 192), UvSphereVertex(128, 192, 50, 7));
  ASSERT_EQ(BoundaryLoops(punched).size(), 1u);
  EXPECT_EQ(BoundaryLoops(punched)[0].size(), 6u);  // the ring around the removed vertex
  const double before = SurfaceArea(punched);
  const TopologyReport report = CleanTopology(punched);
  EXPECT_EQ(report.holes_closed, 1u);
  EXPECT_EQ(report.holes_left, 0u);
  EXPECT_EQ(UnpairedEdges(punched), 0u) << "closed, and the patch turns the way the mesh does";
  EXPECT_GT(SurfaceArea(punched), before);
  EXPECT_GT(punched.vertices.back().norm(), 0.999);  // the patch lies on the surface

  // A bowl's rim is an opening of the object, not a hole.
  TriangleMesh bowl = UvSphere(Vector3d::Zero(), 1.0, 16, 24, 8);
  const size_t faces = bowl.faces.size();
  const TopologyReport bowl_report = CleanTopology(bowl);
  EXPECT_EQ(bowl_report.holes_closed, 0u);
  EXPECT_EQ(bowl_report.holes_left, 1u);
  EXPECT_EQ(bowl.faces.size(), faces);
}

TEST(MeshTopology, HolesThatTouchAtAVertexAreTwoHoles) {
  // Two punched fans whose rings share one vertex (a pinch, as a clip through a thin
  // neck leaves): the walk round the boundary passes that vertex twice.
  const TriangleMesh sphere = UvSphere(Vector3d::Zero(), 1.0, 128, 192);
  const uint32_t a = UvSphereVertex(128, 192, 50, 7);
  std::map<uint32_t, std::set<uint32_t>> ring;
  for (const auto& f : sphere.faces)
    for (int k = 0; k < 3; ++k) ring[f[k]].insert(f[(k + 1) % 3]);
  uint32_t b = a;
  for (const uint32_t n : ring[a]) {
    for (const uint32_t c : ring[n]) {
      if (c == a || ring[a].contains(c)) continue;
      std::vector<uint32_t> shared;
      std::set_intersection(ring[a].begin(), ring[a].end(), ring[c].begin(), ring[c].end(), std::back_inserter(shared));
      if (shared.size() == 1) b = c;
    }
  }
  ASSERT_NE(b, a) << "no vertex two steps away whose ring touches a's at one vertex";
  TriangleMesh punched = Punch(Punch(sphere, a), b);
  const auto loops = BoundaryLoops(punched);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& loop : loops) {
    EXPECT_EQ(loop.size(), 6u);
    EXPECT_EQ(std::set<uint32_t>(loop.begin(), loop.end()).size(), loop.size()) << "each vertex once";
  }
  const TopologyReport report = CleanTopology(punched);
  EXPECT_EQ(report.holes_closed, 2u);
  EXPECT_EQ(UnpairedEdges(punched), 0u);
}

TEST(MeshTopology, AWalkFromTheBoundaryStepsOnlyOnFlaggedFaces) {
  // A bowl of 8 rings: faces of the two rings at the rim flagged on a quarter of the
  // way round, and faces of the second ring from the bottom flagged all round.
  const TriangleMesh bowl = UvSphere(Vector3d::Zero(), 1.0, 16, 24, 8);
  std::vector<bool> flagged(bowl.faces.size()), near_rim(bowl.faces.size());
  for (size_t f = 0; f < bowl.faces.size(); ++f) {
    const Vector3d c = (bowl.vertices[bowl.faces[f][0]] + bowl.vertices[bowl.faces[f][1]] +
                        bowl.vertices[bowl.faces[f][2]]) / 3.0;
    const double angle = std::atan2(c.y(), c.x());
    near_rim[f] = c.z() > -0.3 && angle > 0.1 && angle < 1.5;
    flagged[f] = near_rim[f] || (c.z() < -0.85 && c.z() > -0.95);
  }
  ASSERT_GT(std::count(near_rim.begin(), near_rim.end(), true), 10);
  ASSERT_GT(std::count(flagged.begin(), flagged.end(), true), std::count(near_rim.begin(), near_rim.end(), true));
  EXPECT_EQ(FacesReachedFromBoundary(bowl, flagged), near_rim) << "the ring near the bottom touches no rim";
  EXPECT_EQ(FacesReachedFromBoundary(bowl, std::vector<bool>(bowl.faces.size(), false)),
            std::vector<bool>(bowl.faces.size(), false));
  const TriangleMesh sphere = UvSphere(Vector3d::Zero(), 1.0, 16, 24);
  EXPECT_EQ(FacesReachedFromBoundary(sphere, std::vector<bool>(sphere.faces.size(), true)),
            std::vector<bool>(sphere.faces.size(), false))
      << "a closed mesh has no boundary to start from";
}

TEST(MeshTopology, KeepFacesCarriesNormalsAndColours) {
  TriangleMesh mesh = UvSphere(Vector3d::Zero(), 1.0, 4, 6);
  mesh.normals = VertexNormals(mesh);
  mesh.colors.assign(mesh.vertices.size(), {1, 2, 3});
  std::vector<bool> keep(mesh.faces.size(), false);
  keep[3] = true;
  const TriangleMesh one = KeepFaces(mesh, keep);
  ASSERT_EQ(one.faces.size(), 1u);
  ASSERT_EQ(one.vertices.size(), 3u);
  ASSERT_EQ(one.normals.size(), 3u);
  ASSERT_EQ(one.colors.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(one.vertices[one.faces[0][k]], mesh.vertices[mesh.faces[3][k]]);
    EXPECT_EQ(one.normals[one.faces[0][k]], mesh.normals[mesh.faces[3][k]]);
  }
  TriangleMesh bad = mesh;
  bad.faces.push_back({0, 1, 999});
  EXPECT_THROW(ConnectedComponents(bad), Error);
}

}  // namespace
}  // namespace ulr
