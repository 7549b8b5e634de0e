#include "render/gl/gpu_mesh.h"

#include <vector>

#include "io/core/error.h"

namespace ulr {

TriangleMesh RecentredMesh(const TriangleMesh& mesh, const Eigen::Vector3d& origin) {
  TriangleMesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v -= origin;
  if (out.normals.size() != out.vertices.size()) out.normals = VertexNormals(mesh);
  return out;
}

GpuMesh::GpuMesh(const TriangleMesh& mesh) {
  const std::vector<Eigen::Vector3d> normals =
      mesh.normals.size() == mesh.vertices.size() ? mesh.normals : VertexNormals(mesh);
  std::vector<float> interleaved;
  interleaved.reserve(mesh.vertices.size() * 6);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) interleaved.push_back(static_cast<float>(mesh.vertices[i][k]));
    for (int k = 0; k < 3; ++k) interleaved.push_back(static_cast<float>(normals[i][k]));
  }
  vertices_ = gl::CreateBuffer();
  glNamedBufferStorage(vertices_.id(), static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                       interleaved.data(), 0);
  indices_ = gl::CreateBuffer();
  glNamedBufferStorage(indices_.id(),
                       static_cast<GLsizeiptr>(mesh.faces.size() * sizeof(mesh.faces[0])),
                       mesh.faces.data(), 0);
  index_count_ = static_cast<GLsizei>(mesh.faces.size() * 3);

  vertex_array_ = gl::CreateVertexArray();
  const GLuint vao = vertex_array_.id();
  glVertexArrayVertexBuffer(vao, 0, vertices_.id(), 0, 6 * sizeof(float));
  glVertexArrayElementBuffer(vao, indices_.id());
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);
  glEnableVertexArrayAttrib(vao, 1);
  glVertexArrayAttribFormat(vao, 1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float));
  glVertexArrayAttribBinding(vao, 1, 0);
  gl::CheckErrors("uploading a mesh");
}

void GpuMesh::Draw() const {
  glBindVertexArray(vertex_array_.id());
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace ulr
