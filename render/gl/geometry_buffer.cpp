#include "render/gl/geometry_buffer.h"

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {

GeometryBuffer::GeometryBuffer(int width, int height) : width_(width), height_(height) {
  positions_ = gl::CreateTexture(GL_TEXTURE_2D);
  glTextureStorage2D(positions_.id(), 1, GL_RGBA32F, width, height);
  normals_ = gl::CreateTexture(GL_TEXTURE_2D);
  glTextureStorage2D(normals_.id(), 1, GL_RGBA32F, width, height);
  for (const GLuint t : {positions_.id(), normals_.id()}) {
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  depth_ = gl::CreateRenderbuffer();
  glNamedRenderbufferStorage(depth_.id(), GL_DEPTH_COMPONENT32F, width, height);
  framebuffer_ = gl::CreateFramebuffer();
  glNamedFramebufferTexture(framebuffer_.id(), GL_COLOR_ATTACHMENT0, positions_.id(), 0);
  glNamedFramebufferTexture(framebuffer_.id(), GL_COLOR_ATTACHMENT1, normals_.id(), 0);
  glNamedFramebufferRenderbuffer(framebuffer_.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glNamedFramebufferDrawBuffers(framebuffer_.id(), 2, buffers);
  const GLenum status = glCheckNamedFramebufferStatus(framebuffer_.id(), GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw Error(StrCat("geometry buffer incomplete (status 0x", std::hex, status, ")"));
  }
  gl::CheckErrors("creating a geometry buffer");
}

void GeometryBuffer::Bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
  glViewport(0, 0, width_, height_);
}

void GeometryBuffer::DrawNearestSurface(GLuint program, GLint clip_uniform, const Eigen::Matrix4f& clip_from_local,
                                        const GpuMesh& mesh) const {
  Bind();
  const float nothing[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, nothing);
  glClearBufferfv(GL_COLOR, 1, nothing);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram(program);
  glUniformMatrix4fv(clip_uniform, 1, GL_FALSE, clip_from_local.data());
  mesh.Draw();
  glUseProgram(0);
}

void GeometryBuffer::ReadDepth(std::vector<float>& depth) const {
  depth.resize(static_cast<size_t>(width_) * height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl::CheckErrors("reading back the geometry buffer's depth");
}

void GeometryBuffer::CopyDepthTo(GLuint framebuffer) const {
  glBlitNamedFramebuffer(framebuffer_.id(), framebuffer, 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

}  // namespace ulr
