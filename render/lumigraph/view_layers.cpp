#include "render/lumigraph/view_layers.h"

#include <algorithm>
#include <cmath>

#include "io/image/image.h"
#include "render/gl/projection.h"

namespace ulr {
namespace {

// Content size of a view's layer: the view scaled so its longest side is at most
// texture_size, keeping its aspect (never stretched).
Eigen::Vector2i LayerContentSizeOf(const PinholeCamera& c, int texture_size) {
  const double scale = std::min(1.0, static_cast<double>(texture_size) / std::max(c.width, c.height));
  return {std::max(1, static_cast<int>(std::lround(c.width * scale))),
          std::max(1, static_cast<int>(std::lround(c.height * scale)))};
}

}  // namespace

// Linear-light area resampling of an sRGB image into RGBA8 sRGB bytes, alpha = mask,
// colour premultiplied by it: resizing and mipmaps then average only what the mask
// keeps, and the background's colour under alpha 0 never bleeds into a silhouette.
std::vector<uint8_t> ViewLayerBytes(const Image& photo, const Image* mask, Eigen::Vector2i content,
                                    int layer_width, int layer_height, const Eigen::Vector3d& gain) {
  Image linear(photo.width, photo.height, 4, 1.0f);
  const Eigen::Vector3f g = gain.cast<float>();
  for (int y = 0; y < photo.height; ++y) {
    for (int x = 0; x < photo.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        linear.at(x, y, c) = g[c] * SrgbToLinear(photo.at(x, y, std::min(c, photo.channels - 1)));
      }
      if (mask != nullptr && !(mask->at(x, y, 0) > 0.5f)) {
        for (int c = 0; c < 4; ++c) linear.at(x, y, c) = 0.0f;
      }
    }
  }
  const Image resized = ResizeImage(linear, content.x(), content.y());
  std::vector<uint8_t> bytes(static_cast<size_t>(layer_width) * layer_height * 4, 0);
  for (int y = 0; y < content.y(); ++y) {
    for (int x = 0; x < content.x(); ++x) {
      uint8_t* out = &bytes[(static_cast<size_t>(y) * layer_width + x) * 4];
      for (int c = 0; c < 3; ++c) out[c] = QuantizeUnorm8(LinearToSrgb(resized.at(x, y, c)));
      out[3] = QuantizeUnorm8(resized.at(x, y, 3));
    }
  }
  return bytes;
}

std::vector<uint8_t> ReadViewLayer(const std::filesystem::path& directory, const BundleView& view,
                                   Eigen::Vector2i content, int layer_width, int layer_height) {
  const Image photo = ReadImage(directory / view.image);
  const Image mask = view.mask.empty() ? Image() : ReadImage(directory / view.mask);
  return ViewLayerBytes(photo, mask.empty() ? nullptr : &mask, content, layer_width, layer_height, view.gain);
}

ViewTableRow MakeViewTableRow(const BundleView& v, const Eigen::Vector3d& origin, Eigen::Vector2i content, int lw,
                              int lh) {
  ViewTableRow g{};
  const Rigid3 cam_from_gpu = CamFromLocal(v.cam_from_local, origin);
  const Eigen::Matrix4f m = ToFloat(cam_from_gpu.Matrix());
  std::copy(m.data(), m.data() + 16, g.cam_from_local.begin());
  const PinholeCamera& c = v.camera;
  const float sx = static_cast<float>(content.x()) / static_cast<float>(c.width);
  const float sy = static_cast<float>(content.y()) / static_cast<float>(c.height);
  g.intrinsics[0] = static_cast<float>(c.fx);
  g.intrinsics[1] = static_cast<float>(c.fy);
  g.intrinsics[2] = static_cast<float>(c.cx);
  g.intrinsics[3] = static_cast<float>(c.cy);
  g.image[0] = static_cast<float>(c.width);
  g.image[1] = static_cast<float>(c.height);
  g.image[2] = 0.0f;
  g.image[3] = 0.0f;
  g.layer[0] = sx / static_cast<float>(lw);
  g.layer[1] = sy / static_cast<float>(lh);
  g.layer[2] = static_cast<float>(1.0 / (std::min(c.fx, c.fy) * std::min(sx, sy)));
  g.layer[3] = 0.0f;
  const Eigen::Vector3d center = CameraCenter(cam_from_gpu);
  for (int k = 0; k < 3; ++k) g.center[k] = static_cast<float>(center[k]);
  g.center[3] = 1.0f;
  return g;
}

Eigen::Vector2i LayerContentSize(const PinholeCamera& camera, int texture_size) {
  return LayerContentSizeOf(camera, texture_size);
}

ViewLayers::ViewLayers(const std::vector<BundleView>& views, const std::filesystem::path& directory,
                       const Eigen::Vector3d& origin, int texture_size, int lw, int lh, const LayerFilter& filter,
                       ViewLayerCache* cache)
    : colors_(gl::CreateTexture(GL_TEXTURE_2D_ARRAY)), table_(gl::CreateBuffer()) {
  const GLsizei count = static_cast<GLsizei>(views.size());
  // sRGB storage, so sampling decodes to linear and filtering happens in linear.
  const GLuint colors = colors_.id();
  glTextureStorage3D(colors, gl::FullMipLevels(lw, lh), GL_SRGB8_ALPHA8, lw, lh, count);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  std::vector<ViewTableRow> gpu_views(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    const BundleView& v = views[i];
    const Eigen::Vector2i content = LayerContentSize(v.camera, texture_size);
    std::vector<uint8_t> bytes =
        cache != nullptr ? cache->Layer(directory, v, content, lw, lh) : ReadViewLayer(directory, v, content, lw, lh);
    if (filter) filter(i, content, lw, bytes);
    glTextureSubImage3D(colors, 0, 0, 0, static_cast<GLint>(i), lw, lh, 1, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    gpu_views[i] = MakeViewTableRow(v, origin, content, lw, lh);
  }
  glGenerateTextureMipmap(colors);
  glTextureParameteri(colors, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(colors, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(colors, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(colors, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glNamedBufferStorage(table_.id(), static_cast<GLsizeiptr>(gpu_views.size() * sizeof(ViewTableRow)), gpu_views.data(),
                       GL_DYNAMIC_STORAGE_BIT);
  gl::CheckErrors("loading the views");
}

}  // namespace ulr
