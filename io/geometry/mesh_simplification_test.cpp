#include "io/geometry/mesh_simplification.h"

#include <gtest/gtest.h>

#include "io/geometry/surface_distance.h"
#include "tests/uv_sphere.h"

namespace ulr {
namespace {

// A finely tessellated sphere down to a tenth of its faces: within the count, the
// surface where it was (the reported error bounds what a chamfer measures), the kept
// vertices carrying their own normals and colours.
TEST(MeshSimplification, ASphereKeepsItsShapeAtATenthOfItsFaces) {
  TriangleMesh sphere = testkit::UvSphere(Eigen::Vector3d(0.3, -0.2, 0.1), 1.0, 120, 240);
  sphere.normals = VertexNormals(sphere);
  sphere.colors.assign(sphere.vertices.size(), {10, 20, 30});
  for (size_t v = 0; v < sphere.colors.size(); ++v) sphere.colors[v][0] = static_cast<uint8_t>(v % 251);
  const size_t max_faces = sphere.faces.size() / 10;
  const SimplifiedMesh s = SimplifyMesh(sphere, max_faces);
  EXPECT_TRUE(s.simplified);
  EXPECT_EQ(s.faces_before, sphere.faces.size());
  EXPECT_LE(s.mesh.faces.size(), max_faces);
  EXPECT_GT(s.mesh.faces.size(), max_faces / 2);
  EXPECT_GT(s.error, 0.0);
  EXPECT_LT(s.error, 0.01);
  const ChamferDistance d = MeasureChamfer(s.mesh, sphere, 5000);
  EXPECT_LT(d.Symmetric(), 0.002);
  EXPECT_LT(std::max(d.a_to_b_p90, d.b_to_a_p90), 2.0 * s.error + 1e-4);
  ASSERT_EQ(s.mesh.normals.size(), s.mesh.vertices.size());
  ASSERT_EQ(s.mesh.colors.size(), s.mesh.vertices.size());
  // Every kept vertex is one of the input's with its own attributes.
  for (size_t v = 0; v < s.mesh.vertices.size(); v += 97) {
    bool found = false;
    for (size_t w = 0; w < sphere.vertices.size() && !found; ++w) {
      found = sphere.vertices[w] == s.mesh.vertices[v] && sphere.normals[w] == s.mesh.normals[v] &&
              sphere.colors[w] == s.mesh.colors[v];
    }
    EXPECT_TRUE(found) << v;
  }
}

// Georeferenced (ECEF, ~4e6 m from the origin): float would keep half-metre steps; the
// re-centring keeps the same error as at the origin.
TEST(MeshSimplification, FarFromTheOriginAsAccurateAsNearIt) {
  const Eigen::Vector3d ecef(-3.94e6, 3.36e6, 3.70e6);
  const SimplifiedMesh near = SimplifyMesh(testkit::UvSphere(Eigen::Vector3d::Zero(), 2.0, 60, 120), 2000);
  const TriangleMesh far_sphere = testkit::UvSphere(ecef, 2.0, 60, 120);
  const SimplifiedMesh far = SimplifyMesh(far_sphere, 2000);
  EXPECT_EQ(far.mesh.faces.size(), near.mesh.faces.size());
  EXPECT_NEAR(far.error, near.error, 1e-3);
  double worst = 0.0;
  for (const Eigen::Vector3d& v : far.mesh.vertices) worst = std::max(worst, std::abs((v - ecef).norm() - 2.0));
  EXPECT_LT(worst, 1e-9);  // kept vertices are the input's, in double
}

TEST(MeshSimplification, SmallEnoughIsReturnedAsItIsAndBadInputIsAnError) {
  const TriangleMesh small = testkit::UvSphere(Eigen::Vector3d::Zero(), 1.0, 8, 16);
  const SimplifiedMesh s = SimplifyMesh(small, small.faces.size());
  EXPECT_FALSE(s.simplified);
  EXPECT_EQ(s.mesh.faces, small.faces);
  EXPECT_EQ(s.error, 0.0);
  EXPECT_THROW(SimplifyMesh(small, 0), Error);
  TriangleMesh broken = small;
  broken.faces.push_back({0, 1, static_cast<uint32_t>(small.vertices.size())});
  EXPECT_THROW(SimplifyMesh(broken, 10), Error);
}

}  // namespace
}  // namespace ulr
