// The source views on the GPU: one layer of a texture array per view (sRGB, colour
// premultiplied by the mask, mipmapped) and the table of their cameras the blend reads
// (a shader storage buffer: no limit on the number of views).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"
#include "io/image/image.h"
#include "render/gl/gl_objects.h"
#include "render/lumigraph/view_layer_cache.h"

namespace ulr {

// The size a view takes in its layer: scaled so its longest side is at most
// texture_size, keeping its aspect (never stretched, never upscaled).
Eigen::Vector2i LayerContentSize(const PinholeCamera& camera, int texture_size);

// One view's layer as the GPU holds it: RGBA8, sRGB-encoded, layer_width x layer_height
// with the view resized (in linear light) to `content` at the top-left, colour
// premultiplied by the mask (alpha; null: no mask) and zero elsewhere. `gain`: the view's
// appearance (BundleView::gain), applied in linear light before anything else.
std::vector<uint8_t> ViewLayerBytes(const Image& photo, const Image* mask, Eigen::Vector2i content,
                                    int layer_width, int layer_height,
                                    const Eigen::Vector3d& gain = Eigen::Vector3d::Ones());

// ViewLayerBytes of a bundle view: its photo and mask read from under `directory`, its
// gain applied. Throws ulr::Error on an unreadable image.
std::vector<uint8_t> ReadViewLayer(const std::filesystem::path& directory, const BundleView& view,
                                   Eigen::Vector2i content, int layer_width, int layer_height);

// One row of the cameras table (`View` in lumigraph_blend.glsl, std430 and as the web
// viewer's data texture holds it: 8 vec4 per view).
struct ViewTableRow {
  std::array<float, 16> cam_from_local;  // column-major, the GPU frame (local - origin)
  std::array<float, 4> intrinsics;       // fx, fy, cx, cy in the view's pixels
  std::array<float, 4> image;            // width, height
  std::array<float, 4> layer;            // uv = pixel * layer.xy; z: angle of one depth texel
  std::array<float, 4> center;           // camera centre, GPU frame
};
static_assert(sizeof(ViewTableRow) == 128);
ViewTableRow MakeViewTableRow(const BundleView& view, const Eigen::Vector3d& origin, Eigen::Vector2i content,
                              int layer_width, int layer_height);

// Changes a view's layer bytes before upload (view index, content size, layer width,
// the bytes): `ulr export-web` passes the JPEG round trip, so the native renderer sees
// what a browser will.
using LayerFilter = std::function<void(size_t, Eigen::Vector2i, int, std::vector<uint8_t>&)>;

class ViewLayers {
 public:
  // Reads each view's photo (and mask) from `directory`, or takes its layer from `cache`
  // (optional) where an earlier renderer made it; poses go to the GPU relative to
  // `origin` (subtracted in double). Throws ulr::Error on an unreadable image.
  ViewLayers(const std::vector<BundleView>& views, const std::filesystem::path& directory,
             const Eigen::Vector3d& origin, int texture_size, int layer_width, int layer_height,
             const LayerFilter& filter = {}, ViewLayerCache* cache = nullptr);

  GLuint colors() const { return colors_.id(); }  // GL_TEXTURE_2D_ARRAY
  GLuint table() const { return table_.id(); }    // the `Views` SSBO of lumigraph.frag

 private:
  gl::Texture colors_;
  gl::Buffer table_;
};

}  // namespace ulr
