#include "io/geometry/mesh_simplification.h"

#include <meshoptimizer.h>

#include <limits>
#include <vector>

namespace ulr {

SimplifiedMesh SimplifyMesh(const TriangleMesh& mesh, size_t max_faces) {
  if (max_faces == 0) throw Error("SimplifyMesh: max_faces must be at least 1");
  internal::CheckFaceIndices(mesh, "SimplifyMesh");
  SimplifiedMesh out;
  out.faces_before = mesh.faces.size();
  if (mesh.faces.size() <= max_faces) {
    out.mesh = mesh;
    return out;
  }
  // Float positions about the box's centre: a georeferenced model (millions of metres
  // from its origin) keeps its millimetres.
  const Aabb box = BoundingBox(mesh);
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  std::vector<float> positions;
  positions.reserve(3 * mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(v[k] - centre[k]));
  }
  std::vector<unsigned int> indices;
  indices.reserve(3 * mesh.faces.size());
  for (const auto& f : mesh.faces) indices.insert(indices.end(), f.begin(), f.end());

  std::vector<unsigned int> kept(indices.size());
  float relative_error = 0.0f;
  // No error limit: the face count decides; the error is reported instead.
  const size_t count = meshopt_simplify(kept.data(), indices.data(), indices.size(), positions.data(),
                                        mesh.vertices.size(), 3 * sizeof(float), 3 * max_faces,
                                        std::numeric_limits<float>::max(), 0, &relative_error);
  kept.resize(count);
  const float scale = meshopt_simplifyScale(positions.data(), mesh.vertices.size(), 3 * sizeof(float));
  out.error = static_cast<double>(relative_error) * static_cast<double>(scale);
  out.simplified = true;

  // Only the vertices the kept faces use, in their original order, with their attributes.
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const unsigned int i : kept) used[i] = true;
  std::vector<uint32_t> remap(mesh.vertices.size(), 0);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (used[v]) {
      remap[v] = static_cast<uint32_t>(out.mesh.vertices.size());
      out.mesh.vertices.push_back(mesh.vertices[v]);
      if (!mesh.normals.empty()) out.mesh.normals.push_back(mesh.normals[v]);
      if (!mesh.colors.empty()) out.mesh.colors.push_back(mesh.colors[v]);
    }
  }
  for (size_t i = 0; i + 2 < kept.size(); i += 3) {
    out.mesh.faces.push_back({remap[kept[i]], remap[kept[i + 1]], remap[kept[i + 2]]});
  }
  return out;
}

}  // namespace ulr
