// The unstructured lumigraph renderer (Berrier et al., section IV, on GL 4.5), as small
// owned passes: the views (view_layers.h: a texture array of premultiplied photos and an
// SSBO of cameras, no camera limit) and their depth maps (depth_maps.h) made at load;
// per frame a pre-pass of the proxy into a geometry buffer, view selection per tile
// (selection_pass.h), and the blend as one full-screen pass over each covered pixel;
// the source cameras' frusta (camera_frusta.h) on request.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/bundle/bundle.h"
#include "io/image/image.h"
#include "render/lumigraph/blend_settings.h"
#include "render/lumigraph/view_layers.h"

namespace ulr {

// GPU memory the views take at a texture size: RGBA8 with mipmaps plus R32F depth.
struct GpuMemoryEstimate {
  int texture_size;
  int layer_width;
  int layer_height;
  double color_bytes;
  double depth_bytes;
  double total_bytes() const { return color_bytes + depth_bytes; }
};
GpuMemoryEstimate EstimateGpuMemory(const std::vector<BundleView>& views, int texture_size);
// The largest texture size <= requested whose estimate fits the budget, at least 16;
// throws ulr::Error when not even 16 px textures fit.
int FitTextureSize(const std::vector<BundleView>& views, int requested, double budget_bytes);

// Views 0, stride, 2 stride, ... (LumigraphLoadOptions::view_stride).
std::vector<BundleView> EveryNthView(const std::vector<BundleView>& views, int stride);

// `fragment_source` with the weight functions (lumigraph_weights.glsl) prepended.
std::string WithWeights(std::string_view fragment_source);
// The blend's fragment shader (without #version): the variant's defines, the weights,
// the shared blend (lumigraph_blend.glsl) and a platform file — "lumigraph.frag" (GL
// 4.5) or "lumigraph_web.frag" (GLSL ES 3.00, which the web viewer assembles the same way).
std::string LumigraphFragmentSource(std::string_view platform_file, bool selection, bool buehler);

class LumigraphRenderer {
 public:
  // Needs a current GL 4.5 context for its whole life. Reads every blend-set view's
  // image (and mask) and renders the depth maps. Throws ulr::Error on unreadable images.
  LumigraphRenderer(const Bundle& bundle, const std::filesystem::path& bundle_directory,
                    const LumigraphLoadOptions& options);
  ~LumigraphRenderer();

  // Draws with another proxy (the bundle's local frame) from now on: its depth maps made
  // again, the photos kept as loaded. Comparing proxies on the same views costs one load.
  void ReplaceProxy(const TriangleMesh& mesh);

  // RGBA float of the camera's size: linear colour, alpha coverage of the proxy.
  // Draw() then ReadBack().
  Image Render(const PinholeCamera& camera, const Rigid3& cam_from_local,
               const BlendSettings& settings);

  // Draws into the renderer's offscreen target (sized to the camera).
  void Draw(const PinholeCamera& camera, const Rigid3& cam_from_local, const BlendSettings& settings);
  // Adds the source cameras as frusta (Berrier et al., Fig. 2) to what Draw() drew.
  void DrawFrusta(const PinholeCamera& camera, const Rigid3& cam_from_local);
  Image ReadBack() const;
  // What the GPU spent on the last Draw(), milliseconds (GL_TIME_ELAPSED; waits for it to
  // finish): without the readback, which a wall clock round Render() counts too. 0
  // before the first Draw().
  double LastDrawGpuMilliseconds() const;
  // What the last Draw()'s view selection did (zeros when it did not select).
  struct SelectionStats {
    double cpu_ms = 0.0;             // reading the depth back, selecting, uploading
    double mean_views = 0.0;         // views in a covered tile's list
    double max_dropped_share = 0.0;  // the largest share a tile lets its dropped views carry
    int covered_tiles = 0;
    double fallback_share = 0.0;     // of the drawn pixels, those that blended every view
  };
  SelectionStats LastSelectionStats() const;
  // Copies the target to the current default framebuffer (a window), flipping rows;
  // stretched (bilinear) when the last Draw() was smaller than the window.
  void PresentToWindow(int framebuffer_width, int framebuffer_height) const;

  double auto_alpha() const { return auto_alpha_; }
  int texture_size() const { return texture_size_; }
  const GpuMemoryEstimate& gpu_memory() const { return memory_; }

 private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  // Subtracted (in double) before anything becomes float: the GPU frame is the local
  // frame re-centred once more, x_gpu = x_local - origin, so poses go through CamFromLocal.
  Eigen::Vector3d gpu_origin_;
  SceneFrame scene_;
  double auto_alpha_ = 16.0;
  int texture_size_ = 0;
  GpuMemoryEstimate memory_{};
};

}  // namespace ulr
