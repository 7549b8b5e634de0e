// Per-view depth maps of the proxy, for the blend's occlusion test: one R32F layer per
// view at its colour layer's resolution, camera-frame depth (float max where the proxy
// is not seen).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"
#include "render/gl/gl_objects.h"
#include "render/gl/gpu_mesh.h"

namespace ulr {

// Scene radii either side of the scene centre's depth that a depth map's range spans.
inline constexpr double kDepthMapMargin = 4.0;

// Clip space of view's depth map: its camera scaled to the layer's content (at the
// layer's top-left), near and far round the scene's sphere; the web viewer draws its
// depth maps with the same matrices.
Eigen::Matrix4d DepthMapClip(const BundleView& view, const Eigen::Vector3d& origin, double radius,
                             Eigen::Vector2i content, int layer_width, int layer_height);

class DepthMaps {
 public:
  // Renders `mesh` (already re-centred on `origin`) from every view; `radius` bounds the
  // scene for the depth range.
  DepthMaps(const std::vector<BundleView>& views, const GpuMesh& mesh, const Eigen::Vector3d& origin,
            double radius, int texture_size, int layer_width, int layer_height);

  GLuint texture() const { return texture_.id(); }  // GL_TEXTURE_2D_ARRAY

 private:
  gl::Texture texture_;
};

}  // namespace ulr
