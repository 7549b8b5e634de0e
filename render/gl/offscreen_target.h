// A framebuffer that is not on any screen: a float colour texture and a depth buffer.
#pragma once

#include "io/image/image.h"
#include "render/gl/gl_objects.h"

namespace ulr {

// The largest width or height an offscreen target may have on this driver.
int MaxRenderTargetSize();

class OffscreenTarget {
 public:
  // RGBA32F colour (linear radiance may exceed 1) and 32-bit float depth. Throws
  // ulr::Error if the size exceeds the driver's limit or the framebuffer is incomplete.
  OffscreenTarget(int width, int height);

  // Binds for drawing and sets the viewport to the whole target.
  void Bind() const;
  // Reads the colour attachment, top row first (see render/projection.h).
  Image ReadRgba() const;

  GLuint framebuffer() const { return framebuffer_.id(); }
  GLuint color_texture() const { return color_.id(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_;
  int height_;
  gl::Texture color_;
  gl::Renderbuffer depth_;
  gl::Framebuffer framebuffer_;
};

}  // namespace ulr
