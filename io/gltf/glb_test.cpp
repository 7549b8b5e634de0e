#include "io/gltf/glb.h"

#include <gtest/gtest.h>

#include <cstring>

#include "io/core/error.h"
#include "tests/uv_sphere.h"

namespace ulr {
namespace {

TriangleMesh FarAwayMesh() {
  // Georeferenced: a metre-sized sphere 4,000 km from the origin, where float keeps ~0.25 m.
  TriangleMesh mesh = testkit::UvSphere(Eigen::Vector3d::Zero(), 1.0, 12, 24);
  for (Eigen::Vector3d& v : mesh.vertices) v += Eigen::Vector3d(4.0e6, -2.5e6, 310.0);
  return mesh;
}

TEST(Glb, RoundTripsTheMeshRecentredInDoubleBeforeFloat) {
  const TriangleMesh mesh = FarAwayMesh();
  const Eigen::Vector3d origin(4.0e6, -2.5e6, 310.0);
  const std::string bytes = GlbBytes(mesh, origin);
  EXPECT_EQ(bytes.size() % 4, 0u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  const GlbMesh back = ParseGlb(bytes, "proxy.glb");
  ASSERT_EQ(back.mesh.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(back.mesh.faces, mesh.faces);
  EXPECT_EQ(back.translation, origin);
  double worst = 0.0, worst_normal = 0.0;
  const std::vector<Eigen::Vector3d> normals = VertexNormals(mesh);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    worst = std::max(worst, (back.mesh.vertices[i] + back.translation - mesh.vertices[i]).norm());
    worst_normal = std::max(worst_normal, (back.mesh.normals[i] - normals[i].normalized()).norm());
  }
  EXPECT_LT(worst, 1e-6);  // float of the re-centred positions; 0.25 m had it not been re-centred
  EXPECT_LT(worst_normal, 1e-6);
}

TEST(Glb, HostileBytesAreRefusedNamingTheFile) {
  const std::string good = GlbBytes(testkit::UvSphere(Eigen::Vector3d::Zero(), 1.0, 6, 12), Eigen::Vector3d::Zero());
  auto expect_refused = [](const std::string& bytes, const char* what) {
    try {
      ParseGlb(bytes, "hostile.glb");
      ADD_FAILURE() << what << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("hostile.glb"), std::string::npos) << what << ": " << e.what();
    }
  };
  expect_refused("", "empty");
  expect_refused(good.substr(0, good.size() / 2), "truncated");
  std::string bad_magic = good;
  bad_magic[0] = 'x';
  expect_refused(bad_magic, "magic");
  std::string long_json = good;
  const uint32_t huge = 0x7fffffff;
  std::memcpy(long_json.data() + 12, &huge, 4);
  expect_refused(long_json, "a JSON chunk past the end");
  // A face index past the vertices, in the BIN chunk's last index.
  std::string bad_index = good;
  const uint32_t past = 1u << 30;
  std::memcpy(bad_index.data() + bad_index.size() - 4, &past, 4);
  expect_refused(bad_index, "index out of range");
}

}  // namespace
}  // namespace ulr
