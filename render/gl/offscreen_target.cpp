#include "render/gl/offscreen_target.h"

#include <algorithm>

#include "io/core/error.h"

namespace ulr {

int MaxRenderTargetSize() {
  GLint renderbuffer = 0, texture = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &texture);
  return std::min(renderbuffer, texture);
}

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
  const int max_size = MaxRenderTargetSize();
  if (width <= 0 || height <= 0 || width > max_size || height > max_size) {
    throw Error(StrCat("offscreen target ", width, "x", height,
                       " is outside what this OpenGL driver supports (max ", max_size, ")"));
  }
  color_ = gl::CreateTexture(GL_TEXTURE_2D);
  glTextureStorage2D(color_.id(), 1, GL_RGBA32F, width, height);
  depth_ = gl::CreateRenderbuffer();
  glNamedRenderbufferStorage(depth_.id(), GL_DEPTH_COMPONENT32F, width, height);
  framebuffer_ = gl::CreateFramebuffer();
  glNamedFramebufferTexture(framebuffer_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
  glNamedFramebufferRenderbuffer(framebuffer_.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                 depth_.id());
  const GLenum status = glCheckNamedFramebufferStatus(framebuffer_.id(), GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw Error(StrCat("offscreen framebuffer incomplete (status 0x", std::hex, status, ")"));
  }
  gl::CheckErrors("creating an offscreen target");
}

void OffscreenTarget::Bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
  glViewport(0, 0, width_, height_);
}

Image OffscreenTarget::ReadRgba() const {
  Image image(width_, height_, 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(color_.id(), 0, GL_RGBA, GL_FLOAT,
                    static_cast<GLsizei>(image.data.size() * sizeof(float)), image.data.data());
  gl::CheckErrors("reading back an offscreen target");
  return image;
}

}  // namespace ulr
