// What the depth pre-pass leaves for the passes after it: per pixel the nearest
// surface's position and normal (RGBA32F each; position.w = 1 where the proxy covers
// the pixel, 0 elsewhere) and its depth. The blend then shades each covered pixel
// exactly once, in a full-screen pass: a rasterizer that shades pixels in blocks (a
// software one, or any GPU in 2x2 quads) would otherwise shade every block once per
// small triangle that touches it.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "render/gl/gl_objects.h"
#include "render/gl/gpu_mesh.h"

namespace ulr {

class GeometryBuffer {
 public:
  GeometryBuffer(int width, int height);  // throws ulr::Error if the framebuffer is incomplete

  // Binds for drawing (both colour attachments) and sets the viewport.
  void Bind() const;
  // Clears the buffer (nothing covered, depth 1) and draws `mesh` into it with `program`
  // (lumigraph.vert and lumigraph_prepass.frag; `clip_uniform`: its u_clip_from_local),
  // depth-tested, both faces, unblended: the nearest surface per pixel. Leaves it bound.
  void DrawNearestSurface(GLuint program, GLint clip_uniform, const Eigen::Matrix4f& clip_from_local,
                          const GpuMesh& mesh) const;
  // Window depth in [0, 1] (1: nothing drawn), framebuffer rows; waits for the drawing.
  void ReadDepth(std::vector<float>& depth) const;
  // Copies the depth into another framebuffer of the same size (so lines drawn there
  // later are hidden by the surface).
  void CopyDepthTo(GLuint framebuffer) const;

  GLuint positions() const { return positions_.id(); }
  GLuint normals() const { return normals_.id(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_;
  int height_;
  gl::Texture positions_;
  gl::Texture normals_;
  gl::Renderbuffer depth_;
  gl::Framebuffer framebuffer_;
};

}  // namespace ulr
