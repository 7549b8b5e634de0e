// The source cameras drawn as frusta (Berrier et al., Fig. 2): lines over a render.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"
#include "render/gl/gl_objects.h"

namespace ulr {

class CameraFrusta {
 public:
  // Each view's frustum `depth` deep, relative to `origin` (the GPU frame).
  CameraFrusta(const std::vector<BundleView>& views, const Eigen::Vector3d& origin, double depth);
  // Draws into the bound framebuffer (depth-tested against what it holds).
  void Draw(const Eigen::Matrix4f& clip_from_gpu) const;

 private:
  gl::Program program_;
  gl::Buffer lines_;
  gl::VertexArray vertex_array_;
  GLsizei vertex_count_ = 0;
};

}  // namespace ulr
