// A TriangleMesh on the GPU: float positions and normals, 32-bit indices.
#pragma once

#include "io/geometry/mesh.h"
#include "render/gl/gl_objects.h"

namespace ulr {

// `mesh` with `origin` subtracted (in double) from its vertices, normals filled in: what
// a GpuMesh is made from.
TriangleMesh RecentredMesh(const TriangleMesh& mesh, const Eigen::Vector3d& origin);

class GpuMesh {
 public:
  // Vertices must already be re-centred (the bundle's local frame): they become float.
  explicit GpuMesh(const TriangleMesh& mesh);
  // Draws all triangles with whatever program is bound. Attribute 0: position, 1: normal.
  void Draw() const;

 private:
  gl::Buffer vertices_;
  gl::Buffer indices_;
  gl::VertexArray vertex_array_;
  GLsizei index_count_ = 0;
};

}  // namespace ulr
