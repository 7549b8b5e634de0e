#include "pipeline/web/web_export.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/paths.h"
#include "io/geometry/mesh_simplification.h"
#include "io/gltf/glb.h"
#include "io/image/encoded_image.h"
#include "io/image/image.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/eval/reference_views.h"
#include "pipeline/eval/scoring.h"
#include "pipeline/interrupt.h"
#include "pipeline/progress.h"
#include "pipeline/web/web_site_files.h"
#include "render/context/headless_context.h"
#include "render/gl/projection.h"
#include "render/gl/shader_library.h"
#include "render/lumigraph/blend_weights.h"
#include "render/lumigraph/depth_maps.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

constexpr std::array<int, 8> kJpegQualities = {95, 90, 85, 80, 70, 60, 50, 40};
constexpr size_t kSampleViews = 6;       // views encoded per size to estimate a view's bytes
constexpr double kEstimateMargin = 0.95;  // of the download budget the estimate may fill
constexpr double kJsonBytesPerView = 1400;  // lumigraph.json's row of numbers per view
// The proxy may take this share of the download: beyond it a coarser proxy costs the
// picture less than fewer or smaller views would (the blend hides a proxy's error of a
// few texels: Buehler et al., "geometric fidelity").
constexpr double kMeshShareOfBudget = 0.2;

// The bundle's mesh, simplified until its glb fits `bytes` (the bundle's own if it does).
TriangleMesh MeshWithin(const TriangleMesh& mesh, const Eigen::Vector3d& origin, double bytes) {
  TriangleMesh out = mesh;
  double size = static_cast<double>(GlbBytes(out, origin).size());
  size_t faces = mesh.faces.size();
  while (size > bytes && faces > 16) {
    // glb bytes grow about linearly with faces: aim just below, then halve until it fits.
    faces = std::max<size_t>(16, std::min(faces / 2, static_cast<size_t>(static_cast<double>(faces) * 0.9 * bytes / size)));
    out = SimplifyMesh(mesh, faces).mesh;
    size = static_cast<double>(GlbBytes(out, origin).size());
  }
  return out;
}

// One setting's shipped views: each view's JPEG and (with masks) PNG, as the layer
// filter made them while the setting was measured.
struct ShippedViews {
  std::vector<std::string> jpegs;
  std::vector<std::string> masks;  // empty strings: no mask
  double bytes() const {
    double total = 0.0;
    for (const auto& j : jpegs) total += static_cast<double>(j.size());
    for (const auto& m : masks) total += static_cast<double>(m.size());
    return total;
  }
};

// The layer's content (top-left `content` of a layer_width-wide RGBA8 layer) as RGB and as alpha.
Image8 ContentChannels(const std::vector<uint8_t>& layer, Eigen::Vector2i content, int layer_width, int first,
                       int count) {
  Image8 out{content.x(), content.y(), count, {}};
  out.pixels.resize(static_cast<size_t>(content.x()) * content.y() * count);
  for (int y = 0; y < content.y(); ++y) {
    for (int x = 0; x < content.x(); ++x) {
      for (int c = 0; c < count; ++c) {
        out.pixels[(static_cast<size_t>(y) * content.x() + x) * count + c] =
            layer[(static_cast<size_t>(y) * layer_width + x) * 4 + first + c];
      }
    }
  }
  return out;
}

bool AllOpaque(const Image8& alpha) {
  return std::all_of(alpha.pixels.begin(), alpha.pixels.end(), [](uint8_t a) { return a == 255; });
}

// The encode-decode round trip of a layer's colour at `quality`, in place; the bytes
// shipped kept in `shipped` (view i). Alpha is shipped losslessly (PNG).
LayerFilter JpegRoundTrip(int quality, ShippedViews* shipped) {
  return [quality, shipped](size_t i, Eigen::Vector2i content, int lw, std::vector<uint8_t>& layer) {
    const std::string what = StrCat("view ", i);
    const std::string jpeg = EncodeJpeg(ContentChannels(layer, content, lw, 0, 3), quality, what);
    const Image8 decoded = DecodeImageBytes(jpeg, what);
    for (int y = 0; y < content.y(); ++y) {
      for (int x = 0; x < content.x(); ++x) {
        for (int c = 0; c < 3; ++c) {
          layer[(static_cast<size_t>(y) * lw + x) * 4 + c] =
              decoded.pixels[(static_cast<size_t>(y) * content.x() + x) * decoded.channels + std::min(c, decoded.channels - 1)];
        }
      }
    }
    if (shipped == nullptr) return;
    const Image8 alpha = ContentChannels(layer, content, lw, 3, 1);
    if (shipped->jpegs.size() <= i) {
      shipped->jpegs.resize(i + 1);
      shipped->masks.resize(i + 1);
    }
    shipped->jpegs[i] = jpeg;
    shipped->masks[i] = AllOpaque(alpha) ? std::string() : EncodePng(alpha, what);
  };
}

// Mean bytes of one view's JPEG (at each quality) and mask PNG at a texture size, from
// a few views spread over the capture.
struct ViewBytes {
  std::map<int, double> jpeg;  // quality -> bytes
  double mask = 0.0;
};

std::map<int, ViewBytes> SampleViewBytes(const Bundle& bundle, const fs::path& dir, const std::vector<int>& sizes,
                                         const std::vector<int>& qualities) {
  std::vector<size_t> picks;
  const size_t n = bundle.views.size();
  for (size_t k = 0; k < std::min(kSampleViews, n); ++k) picks.push_back(k * n / std::min(kSampleViews, n));
  std::map<int, ViewBytes> out;
  Progress progress("export-web: sizing views", picks.size());
  for (const size_t i : picks) {
    const BundleView& v = bundle.views[i];
    // Brought down to the largest size once (a 40 MP photo resized a dozen times is
    // minutes); the smaller sizes from that: close enough to count bytes.
    Image photo = ReadImage(dir / v.image);
    Image mask = v.mask.empty() ? Image() : ReadImage(dir / v.mask);
    const Eigen::Vector2i top = LayerContentSize(v.camera, sizes.front());
    if (top.x() < photo.width) {
      photo = ResizeImage(photo, top.x(), top.y());
      if (!mask.empty()) mask = ResizeImage(mask, top.x(), top.y());
    }
    for (const int size : sizes) {
      const Eigen::Vector2i content = LayerContentSize(v.camera, size);
      const std::vector<uint8_t> layer =
          ViewLayerBytes(photo, mask.empty() ? nullptr : &mask, content, content.x(), content.y(), v.gain);
      const Image8 rgb = ContentChannels(layer, content, content.x(), 0, 3);
      const Image8 alpha = ContentChannels(layer, content, content.x(), 3, 1);
      ViewBytes& b = out[size];
      for (const int q : qualities) b.jpeg[q] += static_cast<double>(EncodeJpeg(rgb, q, v.name).size()) / static_cast<double>(picks.size());
      if (!AllOpaque(alpha)) b.mask += static_cast<double>(EncodePng(alpha, v.name).size()) / static_cast<double>(picks.size());
    }
    progress.Advance();
  }
  return out;
}

double SiteBytes() {
  double bytes = 0.0;
  for (const std::string_view f : kWebSiteFiles) bytes += static_cast<double>(WebSiteFile(f).size());
  for (const std::string_view f : kWebShaderFiles) bytes += static_cast<double>(ShaderSource(f).size());
  return bytes;
}

std::vector<float> Floats(const float* data, size_t n) { return std::vector<float>(data, data + n); }

// The row as the viewer's data texture takes it: 32 floats, the matrix first.
nlohmann::ordered_json TableJson(const ViewTableRow& row) {
  std::vector<float> all(row.cam_from_local.begin(), row.cam_from_local.end());
  for (const auto& part : {row.intrinsics, row.image, row.layer, row.center}) all.insert(all.end(), part.begin(), part.end());
  return all;
}

nlohmann::ordered_json PoseJson(const PinholeCamera& c, const Rigid3& cam_from_gpu, const std::string& name) {
  std::vector<double> rotation;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) rotation.push_back(cam_from_gpu.rotation(r, k));
  }
  const Eigen::Vector3d center = CameraCenter(cam_from_gpu);
  return {{"name", name}, {"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
          {"cy", c.cy}, {"rotation", rotation},
          {"translation", {cam_from_gpu.translation.x(), cam_from_gpu.translation.y(), cam_from_gpu.translation.z()}},
          {"center", {center.x(), center.y(), center.z()}}};
}

std::string About(const Bundle& bundle, const WebExportReport& report) {
  const Provenance& p = bundle.provenance;
  std::string inputs;
  for (const std::string& i : p.inputs) inputs += (inputs.empty() ? "" : ", ") + fs::path(i).filename().string();
  return StrCat("Made by ", p.command.empty() ? "ulr" : p.command, inputs.empty() ? "" : " from " + inputs,
                p.ulr_version.empty() ? "" : " (ulr " + p.ulr_version + ")", "; on the web: ",
                DescribeWebSetting(report.chosen, report.bundle_views), ". Unstructured lumigraph rendering ",
                "(Buehler et al. 2001; Berrier et al.'s improved weights).");
}

}  // namespace

void WebExportOptions::Check() const {
  if (!(budget_mb > 0.0 && std::isfinite(budget_mb))) throw Error("--budget-mb: must be a finite number above 0");
  if (!(gpu_memory_mb > 0.0 && std::isfinite(gpu_memory_mb))) throw Error("--gpu-memory: must be a finite number above 0");
  if (max_texture_size < 16 || max_texture_size > 8192) throw Error("--max-texture-size: 16..8192");
  if (texture_size != 0 && (texture_size < 16 || texture_size > 8192)) throw Error("--texture-size: 16..8192");
  if (view_stride < 0 || view_stride > 10000) throw Error("--view-stride: 1..10000");
  if (jpeg_quality != 0 && (jpeg_quality < 1 || jpeg_quality > 100)) throw Error("--jpeg-quality: 1..100");
  if (port < 1 || port > 65535) throw Error("--port: 1..65535");
}

namespace {

// What every setting is scored against, and the full bundle's own score.
struct Scoring {
  std::vector<LoadedReference> references;
  std::vector<Image> full_renders;  // the full bundle (every view, as `ulr render` loads it) at each reference
  std::string scored_against;
};

// The bundle's held-out photos or, without any, the full bundle's renders at four of its
// views (scored where the proxy is drawn). The full bundle is every view as `ulr render`
// loads it (within its default GPU memory: a 45 MP capture at full size would not fit),
// at the largest texture size the export may choose, or the default if that is larger.
Scoring ScoringReferences(const Bundle& bundle, const fs::path& dir, int largest_texture,
                          const std::shared_ptr<ViewLayerCache>& layers) {
  LumigraphLoadOptions full_load;
  full_load.layer_cache = layers;
  full_load.texture_size = std::max(full_load.texture_size, largest_texture);
  LumigraphRenderer full(bundle, dir, full_load);
  Scoring s;
  if (!bundle.heldout_views.empty()) {
    s.scored_against = "held-out photos";
    s.references = LoadReferences(ReferenceViews(dir, "", bundle, nullptr));
    s.full_renders = RenderReferences(full, s.references, BlendSettings{});
    return s;
  }
  s.scored_against = "the full bundle's renders";
  const size_t n = bundle.views.size(), picks = std::min<size_t>(4, n);
  for (size_t k = 0; k < picks; ++k) {
    const BundleView& v = bundle.views[k * n / picks];
    const Image rgba = full.Render(v.camera, v.cam_from_local, BlendSettings{});
    Image coverage(rgba.width, rgba.height, 1, 0.0f);
    for (int y = 0; y < rgba.height; ++y) {
      for (int x = 0; x < rgba.width; ++x) coverage.at(x, y, 0) = rgba.at(x, y, 3);
    }
    s.references.push_back({{v.name, v.camera, v.cam_from_local}, EncodeSrgb(rgba), coverage});
    s.full_renders.push_back(s.references.back().image);
  }
  return s;
}

// Every setting the options allow, its download estimated from a few views encoded at
// each texture size and quality, its GPU memory from the layer layout.
std::vector<WebSetting> EstimatedSettings(const Bundle& bundle, const fs::path& dir, const WebExportOptions& options,
                                          int largest_side, double fixed_bytes) {
  std::vector<int> sizes = CandidateTextureSizes(largest_side, options.max_texture_size);
  if (options.texture_size > 0) sizes = {std::min(options.texture_size, largest_side)};
  std::vector<int> strides = CandidateViewStrides(bundle.views.size());
  if (options.view_stride > 0) strides = {options.view_stride};
  std::vector<int> qualities(kJpegQualities.begin(), kJpegQualities.end());
  if (options.jpeg_quality > 0) qualities = {options.jpeg_quality};
  const std::map<int, ViewBytes> sampled = SampleViewBytes(bundle, dir, sizes, qualities);
  std::vector<WebSetting> estimated;
  for (const int stride : strides) {
    const std::vector<BundleView> kept = EveryNthView(bundle.views, stride);
    for (const int size : sizes) {
      const double gpu = EstimateGpuMemory(kept, size).total_bytes();
      const ViewBytes& b = sampled.at(size);
      for (const int q : qualities) {
        const double per_view = b.jpeg.at(q) + b.mask + kJsonBytesPerView;
        estimated.push_back({size, stride, q, kept.size(), fixed_bytes + per_view * static_cast<double>(kept.size()),
                             gpu, 0.0});
      }
    }
  }
  return estimated;
}

// The best setting measured, with what writing it needs.
struct Chosen {
  WebSetting setting;
  ShippedViews views;
  double auto_alpha = 0.0;
  std::vector<Image> renders;
  int layer_width = 0;
  int layer_height = 0;
};

// Each setting worth it rendered as the browser will see it (its JPEGs decoded) and
// scored; fewest dropped views first, thinning given up once a sparser light field falls
// kGiveUpDb below the best. Fills report.measured; throws when none fits once encoded.
Chosen MeasureAndChoose(const Bundle& web_bundle, const fs::path& dir, const std::vector<WebSetting>& worth,
                        const Scoring& scoring, double fixed_bytes, const WebBudget& budget,
                        const std::shared_ptr<ViewLayerCache>& layers, WebExportReport& report) {
  constexpr double kGiveUpDb = 2.0;
  Progress progress("export-web: measuring settings", worth.size());
  Chosen chosen;
  int best = -1;
  for (const WebSetting& candidate : worth) {
    const bool thinner = !report.measured.empty() && report.measured.back().view_stride < candidate.view_stride;
    if (best >= 0 && thinner && report.measured.back().psnr_db < chosen.setting.psnr_db - kGiveUpDb) break;
    ShippedViews shipped;
    LumigraphLoadOptions load;
    load.texture_size = candidate.texture_size;
    load.view_stride = candidate.view_stride;
    load.gpu_memory_mib = 1e9;  // the budget was checked; the renderer must not shrink the textures
    load.layer_filter = JpegRoundTrip(candidate.jpeg_quality, &shipped);
    load.layer_cache = layers;  // each texture size's layers made once
    LumigraphRenderer renderer(web_bundle, dir, load);
    std::vector<Image> renders = RenderReferences(renderer, scoring.references, BlendSettings{});
    WebSetting measured = candidate;
    measured.psnr_db = MeanPsnr(scoring.references, renders);
    measured.download_bytes = fixed_bytes + shipped.bytes() + kJsonBytesPerView * static_cast<double>(candidate.views);
    report.measured.push_back(measured);
    progress.Advance();
    if (measured.download_bytes > budget.download_bytes) continue;  // the estimate was low: it does not fit
    if (best >= 0 && BestMeasured({chosen.setting, measured}) != 1) continue;
    best = static_cast<int>(report.measured.size()) - 1;
    chosen = {measured, std::move(shipped), renderer.auto_alpha(), std::move(renders),
              renderer.gpu_memory().layer_width, renderer.gpu_memory().layer_height};
  }
  if (best < 0) throw Error("--budget-mb: no setting fits once its views are encoded; try a smaller budget");
  return chosen;
}

// lumigraph.json's row for view i, its files written into `staging`.
nlohmann::ordered_json WriteView(const fs::path& staging, size_t i, const BundleView& v, const Chosen& chosen,
                                 const Eigen::Vector3d& origin, double radius) {
  const std::string stem = StrCat("views/", std::string(4 - std::min<size_t>(4, std::to_string(i).size()), '0'), i);
  WriteFileAtomically(staging / (stem + ".jpg"), chosen.views.jpegs.at(i));
  const bool masked = !chosen.views.masks.at(i).empty();
  if (masked) WriteFileAtomically(staging / (stem + ".mask.png"), chosen.views.masks[i]);
  const int lw = chosen.layer_width, lh = chosen.layer_height;
  const Eigen::Vector2i content = LayerContentSize(v.camera, chosen.setting.texture_size);
  const Eigen::Vector3d center = CameraCenter(CamFromLocal(v.cam_from_local, origin));
  const Eigen::Matrix4f clip = ToFloat(DepthMapClip(v, origin, radius, content, lw, lh));
  return {{"name", v.name},
          {"image", stem + ".jpg"},
          {"mask", masked ? nlohmann::ordered_json(stem + ".mask.png") : nlohmann::ordered_json(nullptr)},
          {"content", {content.x(), content.y()}},
          {"width", v.camera.width},
          {"height", v.camera.height},
          {"fy", v.camera.fy},
          {"center", {center.x(), center.y(), center.z()}},
          {"table", TableJson(MakeViewTableRow(v, origin, content, lw, lh))},
          {"depth_clip", Floats(clip.data(), 16)}};
}

double FolderBytes(const fs::path& folder, bool page_itself) {
  double bytes = 0.0;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    const bool page = ext == ".html" || ext == ".css" || ext == ".js";
    if (entry.is_regular_file() && (page_itself || !page)) bytes += static_cast<double>(entry.file_size());
  }
  return bytes;
}

// The folder: the page, the shaders, the proxy, the views and lumigraph.json.
void WriteWebFolder(const fs::path& staging, const WebExportOptions& options, const Bundle& bundle,
                    const std::string& glb, const Scoring& scoring, const Chosen& chosen,
                    const WebExportReport& report) {
  fs::create_directories(staging / "views");
  fs::create_directories(staging / "shaders");
  for (const std::string_view f : kWebSiteFiles) WriteFileAtomically(staging / f, WebSiteFile(f));
  for (const std::string_view f : kWebShaderFiles) WriteFileAtomically(staging / "shaders" / f, ShaderSource(f));
  WriteFileAtomically(staging / "proxy.glb", glb);
  const Eigen::Vector3d origin = bundle.scene.center;  // the renderer's GPU frame
  const std::vector<BundleView> kept = EveryNthView(bundle.views, chosen.setting.view_stride);
  nlohmann::ordered_json views = nlohmann::ordered_json::array();
  double depth_far = 0.0;  // beyond every depth a map holds: the clip's far plane and then some
  for (size_t i = 0; i < kept.size(); ++i) {
    views.push_back(WriteView(staging, i, kept[i], chosen, origin, bundle.scene.radius));
    const double distance = CameraCenter(CamFromLocal(kept[i].cam_from_local, origin)).norm();
    depth_far = std::max(depth_far, distance + (kDepthMapMargin + 1.0) * bundle.scene.radius);
  }
  nlohmann::ordered_json tests = nlohmann::ordered_json::array();
  for (const LoadedReference& r : scoring.references) {
    tests.push_back(PoseJson(r.camera.camera, CamFromLocal(r.camera.cam_from_local, origin), r.camera.name));
  }
  const BlendSettings blend;
  const Eigen::Vector3d up = bundle.scene.up, world = bundle.origin + origin;
  const fs::path bundle_dir = fs::absolute(options.bundle).lexically_normal();
  const WebSetting& s = chosen.setting;
  const nlohmann::ordered_json manifest = {
      {"format", "ulr-web"},
      {"version", 1},
      {"title", (bundle_dir.parent_path().filename() / bundle_dir.filename()).string()},
      {"about", About(bundle, report)},
      {"scene", {{"radius", bundle.scene.radius}, {"up", {up.x(), up.y(), up.z()}},
                 {"center_world", {world.x(), world.y(), world.z()}}}},
      {"mesh", "proxy.glb"},
      {"shaders", std::vector<std::string>(kWebShaderFiles.begin(), kWebShaderFiles.end())},
      {"layer", {{"width", chosen.layer_width}, {"height", chosen.layer_height}}},
      {"auto_alpha", chosen.auto_alpha},
      {"blend", {{"k", blend.k}, {"occlusion", blend.occlusion}, {"depth_epsilon", blend.depth_epsilon},
                 {"border_fade", blend.border_fade}, {"fallback", static_cast<int>(blend.fallback)}}},
      {"depth_far", depth_far},
      {"download_bytes", FolderBytes(staging, false)},  // what the loading bar counts
      {"views", views},
      {"test_cameras", tests},
      {"export", {{"texture_size", s.texture_size}, {"view_stride", s.view_stride},
                  {"jpeg_quality", s.jpeg_quality}, {"views", kept.size()}, {"bundle_views", bundle.views.size()},
                  {"mesh_faces", report.mesh_faces}, {"bundle_mesh_faces", report.bundle_mesh_faces},
                  {"gpu_mib", s.gpu_bytes / (1024.0 * 1024.0)}, {"psnr_db", s.psnr_db},
                  {"full_psnr_db", report.full_psnr_db}, {"vs_full_psnr_db", report.chosen_vs_full_psnr_db},
                  {"scored_against", report.scored_against}}}};
  WriteFileAtomically(staging / "lumigraph.json", manifest.dump(1) + "\n");
}

}  // namespace

WebExportReport RunWebExport(const WebExportOptions& options) {
  options.Check();
  ThrowIfMisplaced({{"the output", options.output}}, {{"the bundle", options.bundle}});
  const Bundle bundle = ReadBundle(options.bundle);
  AtomicDirectory out(options.output, {options.force, {"lumigraph.json"}});
  HeadlessContext context;
  WebExportReport report;
  report.output = options.output;
  report.bundle_views = bundle.views.size();
  int largest = 16;
  for (const BundleView& v : bundle.views) largest = std::max({largest, v.camera.width, v.camera.height});

  // The layers every renderer below uploads, each view at each size made once.
  const auto layers = std::make_shared<ViewLayerCache>();
  const Scoring scoring = ScoringReferences(
      bundle, options.bundle, std::min(largest, std::max(options.max_texture_size, options.texture_size)), layers);
  report.scored_against = scoring.scored_against;
  report.full_psnr_db = MeanPsnr(scoring.references, scoring.full_renders);

  // What the page ships: the views as they are, the proxy perhaps simplified.
  Bundle web_bundle = bundle;
  web_bundle.mesh = MeshWithin(bundle.mesh, bundle.scene.center, kMeshShareOfBudget * options.budget_mb * 1e6);
  report.mesh_faces = web_bundle.mesh.faces.size();
  report.bundle_mesh_faces = bundle.mesh.faces.size();
  const std::string glb = GlbBytes(web_bundle.mesh, bundle.scene.center);
  const double fixed_bytes = SiteBytes() + static_cast<double>(glb.size()) + 4000.0;

  const std::vector<WebSetting> estimated = EstimatedSettings(bundle, options.bundle, options, largest, fixed_bytes);
  const WebBudget budget{options.budget_mb * 1e6, options.gpu_memory_mb * 1024.0 * 1024.0};
  const std::vector<WebSetting> worth =
      SettingsWorthMeasuring(estimated, {budget.download_bytes * kEstimateMargin, budget.gpu_bytes});
  if (worth.empty()) {
    const auto smallest = std::min_element(estimated.begin(), estimated.end(), [](const auto& a, const auto& b) {
      return a.download_bytes < b.download_bytes;
    });
    throw Error(StrCat("--budget-mb ", options.budget_mb, " / --gpu-memory ", options.gpu_memory_mb,
                       " cannot hold even the smallest export (", DescribeWebSetting(*smallest, bundle.views.size()),
                       "): it needs about ", Fixed(smallest->download_bytes / 1e6, 2), " MB to download and ",
                       Fixed(smallest->gpu_bytes / (1024.0 * 1024.0), 2), " MiB of GPU memory"));
  }
  const Chosen chosen = MeasureAndChoose(web_bundle, options.bundle, worth, scoring, fixed_bytes, budget, layers, report);
  report.chosen = chosen.setting;
  report.layer_width = chosen.layer_width;
  report.layer_height = chosen.layer_height;
  for (size_t i = 0; i < chosen.renders.size(); ++i) {
    report.chosen_vs_full_psnr_db +=
        PsnrInMask(scoring.full_renders[i], chosen.renders[i], scoring.references[i].mask) /
        static_cast<double>(chosen.renders.size());
  }

  WriteWebFolder(out.staging(), options, bundle, glb, scoring, chosen, report);
  report.chosen.download_bytes = FolderBytes(out.staging(), true);
  if (report.chosen.download_bytes > budget.download_bytes) {
    throw Error(StrCat("--budget-mb ", options.budget_mb, ": the export came to ",
                       Fixed(report.chosen.download_bytes / 1e6, 2), " MB, over the budget (the estimate was low); ",
                       "try a smaller budget"));
  }
  out.Commit();
  return report;
}

std::string FormatWebExportReport(const WebExportReport& r) {
  const bool heldout = r.scored_against == "held-out photos";
  std::string text = StrCat("settings measured (", heldout ? "held-out PSNR" : "PSNR", " against ", r.scored_against,
                            "):\n");
  for (const WebSetting& s : r.measured) {
    text += StrCat("  ", DescribeWebSetting(s, r.bundle_views), ": ", Fixed(s.psnr_db, 2), " dB, ",
                   Fixed(s.download_bytes / 1e6, 2), " MB, ", Fixed(s.gpu_bytes / (1024.0 * 1024.0), 1), " MiB GPU\n");
  }
  text += StrCat("chosen: ", DescribeWebSetting(r.chosen, r.bundle_views), "\n");
  text += StrCat("  download ", Fixed(r.chosen.download_bytes / 1e6, 2), " MB, GPU ",
                 Fixed(r.chosen.gpu_bytes / (1024.0 * 1024.0), 1), " MiB, layers ", r.layer_width, "x", r.layer_height,
                 "\n");
  text += StrCat("  proxy ", r.mesh_faces, " faces", r.mesh_faces < r.bundle_mesh_faces ? StrCat(" (simplified from ", r.bundle_mesh_faces, ")") : std::string(), "\n");
  if (heldout) {
    text += StrCat("  held-out PSNR ", Fixed(r.chosen.psnr_db, 2), " dB (the full bundle: ", Fixed(r.full_psnr_db, 2),
                   " dB); against the full bundle's renders ", Fixed(r.chosen_vs_full_psnr_db, 2), " dB\n");
  } else {
    text += StrCat("  PSNR against the full bundle's renders at ", "its views (no held-out views): ",
                   Fixed(r.chosen_vs_full_psnr_db, 2), " dB\n");
  }
  text += StrCat("written: ", r.output.string(), "  (preview: ulr export-web ... --serve, or python3 -m http.server ",
                 "--bind 127.0.0.1 --directory ", r.output.string(), ")\n");
  return text;
}

void ServeFolder(const fs::path& folder, int port) {
  if (!fs::is_directory(folder)) ThrowIn(folder, "is not a folder to serve");
  const std::string port_text = std::to_string(port), dir = folder.string();
  std::fprintf(stderr, "serving %s at http://127.0.0.1:%d/ (this machine only; Ctrl-C stops)\n", dir.c_str(), port);
  std::fflush(stderr);
  // Python's http.server (Debian's python3): bound to the loopback address only, so the
  // preview is never reachable from the network.
  ::execlp("python3", "python3", "-m", "http.server", port_text.c_str(), "--bind", "127.0.0.1", "--directory",
           dir.c_str(), static_cast<char*>(nullptr));
  throw Error(StrCat("cannot start python3 -m http.server (is python3 installed?): ", std::strerror(errno)));
}

}  // namespace ulr
