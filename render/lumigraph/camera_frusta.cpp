#include "render/lumigraph/camera_frusta.h"

#include "render/gl/shader_library.h"

namespace ulr {
namespace {

// Line segments of each source camera's frustum, 0.25 scene radii deep.
std::vector<float> FrustumLines(const std::vector<BundleView>& views, const Eigen::Vector3d& origin,
                                double depth) {
  std::vector<float> lines;
  const auto push = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    for (const Eigen::Vector3d* p : {&a, &b}) {
      for (int k = 0; k < 3; ++k) lines.push_back(static_cast<float>((*p)[k] - origin[k]));
    }
  };
  for (const BundleView& v : views) {
    const Rigid3 local_from_cam = Inverse(v.cam_from_local);
    const Eigen::Vector3d center = CameraCenter(v.cam_from_local);
    const PinholeCamera& c = v.camera;
    Eigen::Vector3d corners[4];
    const double us[4] = {0, static_cast<double>(c.width), static_cast<double>(c.width), 0};
    const double vs[4] = {0, 0, static_cast<double>(c.height), static_cast<double>(c.height)};
    for (int k = 0; k < 4; ++k) corners[k] = local_from_cam * (depth * c.Unproject({us[k], vs[k]}));
    for (int k = 0; k < 4; ++k) {
      push(center, corners[k]);
      push(corners[k], corners[(k + 1) % 4]);
    }
  }
  return lines;
}

}  // namespace

CameraFrusta::CameraFrusta(const std::vector<BundleView>& views, const Eigen::Vector3d& origin, double depth)
    : program_(gl::LinkProgram({{GL_VERTEX_SHADER, "lines.vert", ShaderSource("lines.vert")},
                                {GL_FRAGMENT_SHADER, "lines.frag", ShaderSource("lines.frag")}})),
      lines_(gl::CreateBuffer()),
      vertex_array_(gl::CreateVertexArray()) {
  const std::vector<float> lines = FrustumLines(views, origin, depth);
  glNamedBufferStorage(lines_.id(), static_cast<GLsizeiptr>(lines.size() * sizeof(float)), lines.data(), 0);
  const GLuint vao = vertex_array_.id();
  glVertexArrayVertexBuffer(vao, 0, lines_.id(), 0, 3 * sizeof(float));
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);
  vertex_count_ = static_cast<GLsizei>(lines.size() / 3);
}

void CameraFrusta::Draw(const Eigen::Matrix4f& clip_from_gpu) const {
  glUseProgram(program_.id());
  glUniformMatrix4fv(glGetUniformLocation(program_.id(), "u_clip_from_local"), 1, GL_FALSE, clip_from_gpu.data());
  glBindVertexArray(vertex_array_.id());
  glDrawArrays(GL_LINES, 0, vertex_count_);
  glBindVertexArray(0);
  glUseProgram(0);
  gl::CheckErrors("drawing camera frusta");
}

}  // namespace ulr
