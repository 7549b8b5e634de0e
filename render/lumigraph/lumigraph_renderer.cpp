#include "render/lumigraph/lumigraph_renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <optional>
#include <cmath>
#include <limits>

#include "io/core/error.h"
#include "io/core/format.h"
#include "render/gl/gl_objects.h"
#include "render/gl/geometry_buffer.h"
#include "render/gl/gpu_timer.h"
#include "render/gl/gpu_mesh.h"
#include "render/gl/offscreen_target.h"
#include "render/gl/projection.h"
#include "render/gl/shader_library.h"
#include "render/lumigraph/blend_weights.h"
#include "render/lumigraph/camera_frusta.h"
#include "render/lumigraph/depth_maps.h"
#include "render/lumigraph/view_layers.h"
#include "render/lumigraph/selection_pass.h"

namespace ulr {
namespace {

GLint Uniform(GLuint program, const char* name) { return glGetUniformLocation(program, name); }


// log((1 - b) / b): a pixel's kept weight K against the dropped bound D must reach
// exp(this) for D / (D + K) <= b. No budget: nothing may be dropped that weighs.
float LogBudgetOdds(double budget) {
  if (!(budget > 0.0)) return 3.0e38f;
  return static_cast<float>(std::log((1.0 - budget) / budget));
}

}  // namespace

std::vector<BundleView> EveryNthView(const std::vector<BundleView>& views, int stride) {
  std::vector<BundleView> kept;
  for (size_t i = 0; i < views.size(); i += static_cast<size_t>(std::max(stride, 1))) kept.push_back(views[i]);
  return kept;
}

std::string WithWeights(std::string_view fragment_source) {
  return std::string(ShaderSource("lumigraph_weights.glsl")) + "\n" + std::string(fragment_source);
}

std::string LumigraphFragmentSource(std::string_view platform_file, bool selection, bool buehler) {
  return StrCat("#define ULR_SELECTION ", selection ? 1 : 0, "\n#define ULR_BUEHLER ", buehler ? 1 : 0, "\n",
                WithWeights(ShaderSource("lumigraph_blend.glsl")), "\n", ShaderSource(platform_file));
}

GpuMemoryEstimate EstimateGpuMemory(const std::vector<BundleView>& views, int texture_size) {
  int layer_width = 1, layer_height = 1;
  for (const BundleView& v : views) {
    const Eigen::Vector2i content = LayerContentSize(v.camera, texture_size);
    layer_width = std::max(layer_width, content.x());
    layer_height = std::max(layer_height, content.y());
  }
  const double texels = static_cast<double>(layer_width) * layer_height * static_cast<double>(views.size());
  return {texture_size, layer_width, layer_height, texels * 4.0 * 4.0 / 3.0, texels * 4.0};
}

int FitTextureSize(const std::vector<BundleView>& views, int requested, double budget_bytes) {
  constexpr int kFloor = 16;  // below this a view is no picture
  int size = std::max(requested, kFloor);
  while (size > kFloor && EstimateGpuMemory(views, size).total_bytes() > budget_bytes) {
    size = std::max(kFloor, static_cast<int>(size * 0.9));
  }
  const double needed = EstimateGpuMemory(views, size).total_bytes();
  if (needed > budget_bytes) {
    throw Error(StrCat("GPU memory budget (--gpu-memory) of ", Fixed(budget_bytes / (1024.0 * 1024.0), 3),
                       " MiB cannot hold ", views.size(), " views even at ", kFloor, " px: they need ",
                       Fixed(needed / (1024.0 * 1024.0), 3), " MiB"));
  }
  return size;
}

struct LumigraphRenderer::Gpu {
  // The blend program's uniform locations, looked up once at link time.
  struct BlendUniforms {
    explicit BlendUniforms(GLuint program)
        : eye(Uniform(program, "u_eye")),
          view_count(Uniform(program, "u_view_count")),
          mode(Uniform(program, "u_mode")),
          alpha(Uniform(program, "u_alpha")),
          k(Uniform(program, "u_k")),
          occlusion(Uniform(program, "u_occlusion")),
          depth_epsilon(Uniform(program, "u_depth_epsilon")),
          fallback(Uniform(program, "u_fallback")),
          border_fade(Uniform(program, "u_border_fade")),
          viewer_focal(Uniform(program, "u_viewer_focal")),
          colors(Uniform(program, "u_colors")),
          depths(Uniform(program, "u_depths")),
            tile_size(Uniform(program, "u_tile_size")),
          tiles_x(Uniform(program, "u_tiles_x")),
          log_budget_odds(Uniform(program, "u_log_budget_odds")),
        positions(Uniform(program, "u_positions")),
        normals(Uniform(program, "u_normals")) {}
    GLint eye, view_count, mode, alpha, k, occlusion, depth_epsilon, fallback, border_fade,
        viewer_focal, colors, depths, tile_size, tiles_x, log_budget_odds, positions, normals;
  };
  Gpu(GpuMesh proxy, int views_in_bundle) : mesh(std::move(proxy)), view_count(views_in_bundle) {}

  // The blend, one program per variant (view selection on or off, Buehler's weight or
  // not), linked when first used.
  struct BlendVariant {
    gl::Program program;
    std::optional<BlendUniforms> uniforms;
  };
  BlendVariant blend[2][2];
  const BlendVariant& Blend(bool with_selection, bool with_buehler) {
    BlendVariant& v = blend[with_selection ? 1 : 0][with_buehler ? 1 : 0];
    if (!v.program) {
      const std::string source = LumigraphFragmentSource("lumigraph.frag", with_selection, with_buehler);
      v.program =
          gl::LinkProgram({{GL_VERTEX_SHADER, "fullscreen.vert", ShaderSource("fullscreen.vert")},
                           {GL_FRAGMENT_SHADER, "lumigraph_weights.glsl + lumigraph_blend.glsl + lumigraph.frag", source}});
      v.uniforms.emplace(v.program.id());
    }
    return v;
  }

  GpuMesh mesh;
  int view_count = 0;
  std::vector<BundleView> views;  // the loaded ones (every view_stride-th), for new depth maps
  std::optional<ViewLayers> layers;
  std::optional<DepthMaps> depths;
  std::optional<CameraFrusta> frusta;
  std::unique_ptr<OffscreenTarget> target;
  std::unique_ptr<GeometryBuffer> geometry;  // the pre-pass's, the target's size
  gl::Program present;
  gl::VertexArray empty_vertex_array;
  gl::Program prepass;  // the geometry buffer, before the blend
  GLint prepass_clip = -1;
  std::optional<SelectionPass> selection;
  bool selected = false;  // whether the last Draw() selected views
  // The last Draw()'s GPU time (made at the first): the pre-pass and the blend apart, so
  // that the CPU's selection between them does not count as GPU time.
  std::optional<gl::GpuTimer> prepass_timer;
  std::optional<gl::GpuTimer> blend_timer;
};

LumigraphRenderer::LumigraphRenderer(const Bundle& bundle, const std::filesystem::path& directory,
                                     const LumigraphLoadOptions& options)
    : gpu_origin_(bundle.scene.center), scene_(bundle.scene) {
  options.Check();
  const std::vector<BundleView> views = EveryNthView(bundle.views, options.view_stride);
  if (views.empty()) throw Error("lumigraph: the bundle has no views");
  GLint max_layers = 0, max_size = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (static_cast<GLint>(views.size()) > max_layers) {
    throw Error(StrCat("lumigraph: ", views.size(), " views exceed this driver's ", max_layers,
                       " texture-array layers"));
  }
  texture_size_ = FitTextureSize(views, std::min(options.texture_size, static_cast<int>(max_size)),
                                 options.gpu_memory_mib * 1024.0 * 1024.0);
  memory_ = EstimateGpuMemory(views, texture_size_);
  const int lw = memory_.layer_width, lh = memory_.layer_height;
  const GLsizei count = static_cast<GLsizei>(views.size());

  gpu_ = std::make_unique<Gpu>(GpuMesh(RecentredMesh(bundle.mesh, gpu_origin_)), count);
  gpu_->views = views;
  gpu_->Blend(true, false);  // the default's program: a shader error shows at load

  gpu_->layers.emplace(views, directory, gpu_origin_, texture_size_, lw, lh, options.layer_filter,
                       options.layer_cache.get());
  std::vector<Eigen::Vector3d> centers;
  std::vector<SelectionView> selection_views;
  for (const BundleView& v : views) {
    const Rigid3 cam_from_gpu = CamFromLocal(v.cam_from_local, gpu_origin_);
    centers.push_back(CameraCenter(v.cam_from_local));
    selection_views.push_back({v.camera, cam_from_gpu, CameraCenter(cam_from_gpu)});
  }
  gpu_->selection.emplace(std::move(selection_views));
  auto_alpha_ = AutoAlpha(centers, bundle.scene.center);

  // Depth maps, one layer per view, at the colour layer's resolution.
  gpu_->depths.emplace(views, gpu_->mesh, gpu_origin_, bundle.scene.radius, texture_size_, lw, lh);

  gpu_->prepass =
      gl::LinkProgram({{GL_VERTEX_SHADER, "lumigraph.vert", ShaderSource("lumigraph.vert")},
                       {GL_FRAGMENT_SHADER, "lumigraph_prepass.frag", ShaderSource("lumigraph_prepass.frag")}});
  gpu_->prepass_clip = Uniform(gpu_->prepass.id(), "u_clip_from_local");
  gpu_->frusta.emplace(views, gpu_origin_, 0.25 * bundle.scene.radius);
  gpu_->present = gl::LinkProgram({{GL_VERTEX_SHADER, "fullscreen.vert", ShaderSource("fullscreen.vert")},
                                   {GL_FRAGMENT_SHADER, "srgb_encode.glsl + present.frag",
                                    StrCat(ShaderSource("srgb_encode.glsl"), "\n", ShaderSource("present.frag"))}});
  gpu_->empty_vertex_array = gl::CreateVertexArray();
  gl::CheckErrors("loading the lumigraph");
}

LumigraphRenderer::~LumigraphRenderer() = default;

void LumigraphRenderer::ReplaceProxy(const TriangleMesh& mesh) {
  if (mesh.faces.empty()) throw Error("lumigraph: the new proxy has no faces");
  gpu_->mesh = GpuMesh(RecentredMesh(mesh, gpu_origin_));
  gpu_->depths.reset();  // the old maps' textures go before the new ones are made
  gpu_->depths.emplace(gpu_->views, gpu_->mesh, gpu_origin_, scene_.radius, texture_size_, memory_.layer_width,
                       memory_.layer_height);
  gl::CheckErrors("replacing the proxy");
}

Image LumigraphRenderer::Render(const PinholeCamera& camera, const Rigid3& cam_from_local,
                                const BlendSettings& settings) {
  Draw(camera, cam_from_local, settings);
  return ReadBack();
}

Image LumigraphRenderer::ReadBack() const {
  if (!gpu_->target) throw Error("lumigraph: nothing drawn yet");
  return gpu_->target->ReadRgba();
}

void LumigraphRenderer::PresentToWindow(int width, int height) const {
  if (!gpu_->target) return;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(gpu_->present.id());
  const GLuint image = gpu_->target->color_texture();
  glTextureParameteri(image, GL_TEXTURE_MIN_FILTER, GL_LINEAR);  // one level: no mipmaps
  glTextureParameteri(image, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(image, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(image, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTextureUnit(0, image);
  glUniform1i(Uniform(gpu_->present.id(), "u_image"), 0);
  glUniform2f(Uniform(gpu_->present.id(), "u_window"), static_cast<float>(width), static_cast<float>(height));
  glBindVertexArray(gpu_->empty_vertex_array.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  gl::CheckErrors("presenting to the window");
}

void LumigraphRenderer::DrawFrusta(const PinholeCamera& camera, const Rigid3& cam_from_local) {
  if (!gpu_->target) return;
  gpu_->target->Bind();
  const Rigid3 cam_from_gpu = CamFromLocal(cam_from_local, gpu_origin_);
  const Eigen::Matrix4f clip = ToFloat(ClipAroundSphere(camera, cam_from_gpu, scene_.radius, 8.0));
  gpu_->frusta->Draw(clip);
}

void LumigraphRenderer::Draw(const PinholeCamera& camera, const Rigid3& cam_from_local,
                             const BlendSettings& settings) {
  settings.Check();
  const double alpha = settings.alpha > 0.0 ? settings.alpha : auto_alpha_;
  if (!gpu_->target || gpu_->target->width() != camera.width || gpu_->target->height() != camera.height) {
    gpu_->target = std::make_unique<OffscreenTarget>(camera.width, camera.height);
    gpu_->geometry = std::make_unique<GeometryBuffer>(camera.width, camera.height);
  }
  if (!gpu_->prepass_timer) {
    gpu_->prepass_timer.emplace();
    gpu_->blend_timer.emplace();
  }
  const Rigid3 cam_from_gpu = CamFromLocal(cam_from_local, gpu_origin_);
  const Eigen::Matrix4d clip_double = ClipAroundSphere(camera, cam_from_gpu, scene_.radius, 4.0);
  const Eigen::Matrix4f clip = ToFloat(clip_double);
  const Eigen::Vector3d eye_double = CameraCenter(cam_from_gpu);

  // The geometry first: the nearest surface's position and normal per pixel. The blend
  // then runs once per covered pixel, in a full-screen pass: not once per layer of the
  // proxy drawn before the nearest, nor once per small triangle touching a block of pixels.
  gpu_->prepass_timer->Begin();
  gpu_->geometry->DrawNearestSurface(gpu_->prepass.id(), gpu_->prepass_clip, clip, gpu_->mesh);
  gpu_->target->Bind();
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  gpu_->geometry->CopyDepthTo(gpu_->target->framebuffer());  // DrawFrusta's lines are hidden by the surface
  gpu_->prepass_timer->End();

  // Which views each tile needs (the diffuse weight ignores the viewer: nothing to bound).
  gpu_->selected = settings.selection_tile > 0 && settings.mode != BlendMode::kDiffuse;
  if (gpu_->selected) {
    TileSelectionSettings selection;
    selection.tile_size = settings.selection_tile;
    selection.buehler = settings.mode == BlendMode::kBuehler;
    selection.k = settings.k;
    selection.alpha = alpha;
    selection.max_dropped_share = settings.max_dropped_weight;
    // The depth buffer and the blend's positions are float: a margin well beyond their rounding.
    selection.radius_margin = 1e-4 * scene_.radius;
    gpu_->selection->Run(*gpu_->geometry, clip_double, eye_double, selection);
    gpu_->selection->Bind();
    gpu_->target->Bind();
  }

  gpu_->blend_timer->Begin();
  glDisable(GL_DEPTH_TEST);
  const Gpu::BlendVariant& variant = gpu_->Blend(gpu_->selected, settings.mode == BlendMode::kBuehler);
  const GLuint program = variant.program.id();
  const Gpu::BlendUniforms& u = *variant.uniforms;
  glUseProgram(program);
  const Eigen::Vector3f eye = eye_double.cast<float>();
  glUniform3fv(u.eye, 1, eye.data());
  glUniform1i(u.view_count, gpu_->view_count);
  glUniform1i(u.mode, static_cast<int>(settings.mode));
  glUniform1f(u.alpha, static_cast<float>(alpha));
  glUniform1i(u.k, settings.k);
  glUniform1i(u.occlusion, settings.occlusion ? 1 : 0);
  glUniform1f(u.depth_epsilon, static_cast<float>(settings.depth_epsilon));
  glUniform1i(u.fallback, static_cast<int>(settings.fallback));
  glUniform1f(u.border_fade, static_cast<float>(settings.border_fade));
  glUniform1f(u.viewer_focal, static_cast<float>(std::min(camera.fx, camera.fy)));
  glUniform1i(u.tile_size, std::max(settings.selection_tile, 1));
  glUniform1i(u.tiles_x, gpu_->selected ? gpu_->selection->lists().tiles_x : 1);
  glUniform1f(u.log_budget_odds, LogBudgetOdds(settings.max_dropped_weight));
  glBindTextureUnit(0, gpu_->layers->colors());
  glBindTextureUnit(1, gpu_->depths->texture());
  glUniform1i(u.colors, 0);
  glUniform1i(u.depths, 1);
  glBindTextureUnit(2, gpu_->geometry->positions());
  glBindTextureUnit(3, gpu_->geometry->normals());
  glUniform1i(u.positions, 2);
  glUniform1i(u.normals, 3);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, gpu_->layers->table());
  glBindVertexArray(gpu_->empty_vertex_array.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);  // one triangle over the viewport (fullscreen.vert)
  glBindVertexArray(0);
  glEnable(GL_DEPTH_TEST);
  glUseProgram(0);
  gpu_->blend_timer->End();
  gl::CheckErrors("rendering the lumigraph");
}

double LumigraphRenderer::LastDrawGpuMilliseconds() const {
  if (!gpu_->prepass_timer) return 0.0;
  return gpu_->prepass_timer->Milliseconds() + gpu_->blend_timer->Milliseconds();
}

LumigraphRenderer::SelectionStats LumigraphRenderer::LastSelectionStats() const {
  if (!gpu_->selected) return {};
  const TileViewLists& lists = gpu_->selection->lists();
  const auto [drawn_pixels, fallback] = gpu_->selection->PixelCounts();
  const double drawn = static_cast<double>(drawn_pixels);
  return {gpu_->selection->last_cpu_milliseconds(), lists.mean_kept, lists.max_share_bound, lists.covered_tiles,
          drawn > 0.0 ? fallback / drawn : 0.0};
}

}  // namespace ulr
