// The source views on the GPU: one layer of a texture array per view (sRGB, colour
// premultiplied by the mask, mipmapped) and the table of their cameras the blend reads
// (a shader storage buffer: no limit on the number of views).
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"
#include "render/gl/gl_objects.h"

namespace ulr {

// The size a view takes in its layer: scaled so its longest side is at most
// texture_size, keeping its aspect (never stretched, never upscaled).
Eigen::Vector2i LayerContentSize(const PinholeCamera& camera, int texture_size);

class ViewLayers {
 public:
  // Reads each view's photo (and mask) from `directory`; poses go to the GPU relative to
  // `origin` (subtracted in double). Throws ulr::Error on an unreadable image.
  ViewLayers(const std::vector<BundleView>& views, const std::filesystem::path& directory,
             const Eigen::Vector3d& origin, int texture_size, int layer_width, int layer_height);

  GLuint colors() const { return colors_.id(); }  // GL_TEXTURE_2D_ARRAY
  GLuint table() const { return table_.id(); }    // the `Views` SSBO of lumigraph.frag

 private:
  gl::Texture colors_;
  gl::Buffer table_;
};

}  // namespace ulr
