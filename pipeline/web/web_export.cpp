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

// What a scored render is compared with.
struct Reference {
  NamedCamera camera;
  Image image;  // sRGB
  Image mask;   // empty: none
};

std::vector<Image> RenderAll(LumigraphRenderer& renderer, const std::vector<Reference>& references) {
  std::vector<Image> out;
  for (const Reference& r : references) {
    out.push_back(EncodeSrgb(renderer.Render(r.camera.camera, r.camera.cam_from_local, BlendSettings{})));
    ThrowIfInterrupted();
  }
  return out;
}

double MeanPsnr(const std::vector<Reference>& references, const std::vector<Image>& renders) {
  double sum = 0.0;
  for (size_t i = 0; i < references.size(); ++i) sum += ScoreImage(references[i].image, renders[i], references[i].mask).psnr_db;
  return sum / static_cast<double>(references.size());
}

// Mean bytes of one view's JPEG (at each quality) and mask PNG at a texture size, from
// a few views spread over the capture.
struct ViewBytes {
  std::map<int, double> jpeg;  // quality -> bytes
  double mask = 0.0;
};

std::map<int, ViewBytes> SampleViewBytes(const Bundle& bundle, const fs::path& dir, const std::vector<int>& sizes) {
  std::vector<size_t> picks;
  const size_t n = bundle.views.size();
  for (size_t k = 0; k < std::min(kSampleViews, n); ++k) picks.push_back(k * n / std::min(kSampleViews, n));
  std::map<int, ViewBytes> out;
  Progress progress("export-web: sizing views", picks.size());
  for (const size_t i : picks) {
    const BundleView& v = bundle.views[i];
    const Image photo = ReadImage(dir / v.image);
    const Image mask = v.mask.empty() ? Image() : ReadImage(dir / v.mask);
    for (const int size : sizes) {
      const Eigen::Vector2i content = LayerContentSize(v.camera, size);
      const std::vector<uint8_t> layer =
          ViewLayerBytes(photo, mask.empty() ? nullptr : &mask, content, content.x(), content.y());
      const Image8 rgb = ContentChannels(layer, content, content.x(), 0, 3);
      const Image8 alpha = ContentChannels(layer, content, content.x(), 3, 1);
      ViewBytes& b = out[size];
      for (const int q : kJpegQualities) b.jpeg[q] += static_cast<double>(EncodeJpeg(rgb, q, v.name).size()) / static_cast<double>(picks.size());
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
}

WebExportReport RunWebExport(const WebExportOptions& options) {
  options.Check();
  ThrowIfMisplaced({{"the output", options.output}}, {{"the bundle", options.bundle}});
  const Bundle bundle = ReadBundle(options.bundle);
  AtomicDirectory out(options.output, {options.force, {"lumigraph.json"}});
  HeadlessContext context;

  // The references every setting is scored against: held-out photos, or (none in the
  // bundle) the full bundle's own renders at a few of its views.
  WebExportReport report;
  report.output = options.output;
  report.bundle_views = bundle.views.size();
  int largest = 16;
  for (const BundleView& v : bundle.views) largest = std::max({largest, v.camera.width, v.camera.height});
  LumigraphLoadOptions full_load;
  full_load.texture_size = largest;
  full_load.gpu_memory_mib = 1e9;
  std::vector<Reference> references;
  std::vector<Image> full_renders;
  {
    LumigraphRenderer full(bundle, options.bundle, full_load);
    if (!bundle.heldout_views.empty()) {
      report.scored_against = "held-out photos";
      for (const ReferenceView& r : ReferenceViews(options.bundle, "", bundle, nullptr)) {
        references.push_back({r.camera, ReadImage(r.image), r.mask.empty() ? Image() : ReadImage(r.mask)});
      }
      full_renders = RenderAll(full, references);
    } else {
      report.scored_against = "the full bundle's renders";
      const size_t n = bundle.views.size();
      for (size_t k = 0; k < std::min<size_t>(4, n); ++k) {
        const BundleView& v = bundle.views[k * n / std::min<size_t>(4, n)];
        const Image rgba = full.Render(v.camera, v.cam_from_local, BlendSettings{});
        Image coverage(rgba.width, rgba.height, 1, 0.0f);  // scored where the proxy is drawn
        for (int y = 0; y < rgba.height; ++y) {
          for (int x = 0; x < rgba.width; ++x) coverage.at(x, y, 0) = rgba.at(x, y, 3);
        }
        references.push_back({{v.name, v.camera, v.cam_from_local}, EncodeSrgb(rgba), coverage});
        full_renders.push_back(references.back().image);
      }
    }
  }
  report.full_psnr_db = MeanPsnr(references, full_renders);

  // Every setting's size, estimated from a few views encoded at each texture size.
  std::vector<int> sizes = CandidateTextureSizes(largest, options.max_texture_size);
  if (options.texture_size > 0) sizes = {std::min(options.texture_size, largest)};
  std::vector<int> strides = CandidateViewStrides(bundle.views.size());
  if (options.view_stride > 0) strides = {options.view_stride};
  std::vector<int> qualities(kJpegQualities.begin(), kJpegQualities.end());
  if (options.jpeg_quality > 0) qualities = {options.jpeg_quality};
  const std::map<int, ViewBytes> sampled = SampleViewBytes(bundle, options.bundle, sizes);
  // What the page ships: the views as they are, the proxy perhaps simplified.
  Bundle web_bundle = bundle;
  web_bundle.mesh = MeshWithin(bundle.mesh, bundle.scene.center, kMeshShareOfBudget * options.budget_mb * 1e6);
  report.mesh_faces = web_bundle.mesh.faces.size();
  report.bundle_mesh_faces = bundle.mesh.faces.size();
  const std::string glb = GlbBytes(web_bundle.mesh, bundle.scene.center);
  const double fixed_bytes = SiteBytes() + static_cast<double>(glb.size()) + 4000.0;
  std::vector<WebSetting> estimated;
  for (const int stride : strides) {
    const std::vector<BundleView> kept = EveryNthView(bundle.views, stride);
    for (const int size : sizes) {
      const double gpu = EstimateGpuMemory(kept, size).total_bytes();
      for (const int q : qualities) {
        const ViewBytes& b = sampled.at(size);
        const double per_view = (b.jpeg.count(q) ? b.jpeg.at(q) : b.jpeg.begin()->second) + b.mask + kJsonBytesPerView;
        estimated.push_back({size, stride, q, kept.size(), fixed_bytes + per_view * static_cast<double>(kept.size()), gpu, 0.0});
      }
    }
  }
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

  // Each setting worth it rendered as the browser will see it (its JPEGs decoded), scored.
  Progress progress("export-web: measuring settings", worth.size());
  ShippedViews best_views;
  int best = -1;
  double best_auto_alpha = 0.0;
  std::vector<Image> best_renders;
  constexpr double kGiveUpDb = 2.0;  // a sparser light field this far below the best: stop thinning
  for (const WebSetting& candidate : worth) {
    if (best >= 0 && candidate.view_stride > report.chosen.view_stride &&
        !report.measured.empty() && report.measured.back().view_stride < candidate.view_stride &&
        report.measured.back().psnr_db < report.measured[static_cast<size_t>(best)].psnr_db - kGiveUpDb) {
      break;
    }
    ShippedViews shipped;
    LumigraphLoadOptions load;
    load.texture_size = candidate.texture_size;
    load.view_stride = candidate.view_stride;
    load.gpu_memory_mib = 1e9;  // the budget was checked above; the renderer must not shrink it
    load.layer_filter = JpegRoundTrip(candidate.jpeg_quality, &shipped);
    LumigraphRenderer renderer(web_bundle, options.bundle, load);
    std::vector<Image> renders = RenderAll(renderer, references);
    WebSetting measured = candidate;
    measured.psnr_db = MeanPsnr(references, renders);
    measured.download_bytes = fixed_bytes + shipped.bytes() + kJsonBytesPerView * static_cast<double>(candidate.views);
    report.measured.push_back(measured);
    progress.Advance();
    if (measured.download_bytes > budget.download_bytes) continue;  // the estimate was low: it does not fit
    const int now_best = BestMeasured(report.measured);
    if (now_best == static_cast<int>(report.measured.size()) - 1) {
      best = now_best;
      report.chosen = measured;
      best_views = std::move(shipped);
      best_auto_alpha = renderer.auto_alpha();
      best_renders = std::move(renders);
      report.layer_width = renderer.gpu_memory().layer_width;
      report.layer_height = renderer.gpu_memory().layer_height;
    }
  }
  if (best < 0) throw Error(StrCat("--budget-mb ", options.budget_mb, ": no setting fits once its views are encoded"));
  report.chosen = report.measured[static_cast<size_t>(best)];
  report.chosen_vs_full_psnr_db = 0.0;
  for (size_t i = 0; i < best_renders.size(); ++i) {
    report.chosen_vs_full_psnr_db += ScoreImage(full_renders[i], best_renders[i], references[i].mask).psnr_db /
                                      static_cast<double>(best_renders.size());
  }

  // The folder.
  const fs::path staging = out.staging();
  fs::create_directories(staging / "views");
  fs::create_directories(staging / "shaders");
  for (const std::string_view f : kWebSiteFiles) WriteFileAtomically(staging / f, WebSiteFile(f));
  for (const std::string_view f : kWebShaderFiles) WriteFileAtomically(staging / "shaders" / f, ShaderSource(f));
  const Eigen::Vector3d origin = bundle.scene.center;  // the renderer's GPU frame
  WriteFileAtomically(staging / "proxy.glb", glb);
  const std::vector<BundleView> kept = EveryNthView(bundle.views, report.chosen.view_stride);
  const int lw = report.layer_width, lh = report.layer_height;
  nlohmann::ordered_json views = nlohmann::ordered_json::array();
  double depth_far = 0.0;
  for (size_t i = 0; i < kept.size(); ++i) {
    const BundleView& v = kept[i];
    const std::string stem = StrCat("views/", std::string(4 - std::min<size_t>(4, std::to_string(i).size()), '0'), i);
    WriteFileAtomically(staging / (stem + ".jpg"), best_views.jpegs.at(i));
    const bool masked = !best_views.masks.at(i).empty();
    if (masked) WriteFileAtomically(staging / (stem + ".mask.png"), best_views.masks[i]);
    const Eigen::Vector2i content = LayerContentSize(v.camera, report.chosen.texture_size);
    const Rigid3 cam_from_gpu = CamFromLocal(v.cam_from_local, origin);
    const Eigen::Vector3d center = CameraCenter(cam_from_gpu);
    depth_far = std::max(depth_far, center.norm() + (kDepthMapMargin + 1.0) * bundle.scene.radius);
    const Eigen::Matrix4f clip = ToFloat(DepthMapClip(v, origin, bundle.scene.radius, content, lw, lh));
    views.push_back({{"name", v.name},
                     {"image", stem + ".jpg"},
                     {"mask", masked ? nlohmann::ordered_json(stem + ".mask.png") : nlohmann::ordered_json(nullptr)},
                     {"content", {content.x(), content.y()}},
                     {"width", v.camera.width},
                     {"height", v.camera.height},
                     {"fy", v.camera.fy},
                     {"center", {center.x(), center.y(), center.z()}},
                     {"table", TableJson(MakeViewTableRow(v, origin, content, lw, lh))},
                     {"depth_clip", Floats(clip.data(), 16)}});
  }
  nlohmann::ordered_json tests = nlohmann::ordered_json::array();
  for (const Reference& r : references) {
    tests.push_back(PoseJson(r.camera.camera, CamFromLocal(r.camera.cam_from_local, origin), r.camera.name));
  }
  const BlendSettings blend;
  double download = 0.0;
  for (const auto& entry : fs::recursive_directory_iterator(staging)) {
    if (entry.is_regular_file() && entry.path().extension() != ".html" && entry.path().extension() != ".css" &&
        entry.path().extension() != ".js") {
      download += static_cast<double>(entry.file_size());
    }
  }
  const Eigen::Vector3d up = bundle.scene.up;
  nlohmann::ordered_json scene = {
      {"format", "ulr-web"},
      {"version", 1},
      {"title", fs::absolute(options.bundle).lexically_normal().parent_path().filename().string() + "/" +
                    fs::absolute(options.bundle).lexically_normal().filename().string()},
      {"about", About(bundle, report)},
      {"scene", {{"radius", bundle.scene.radius}, {"up", {up.x(), up.y(), up.z()}},
                 {"center_world", {bundle.origin.x() + origin.x(), bundle.origin.y() + origin.y(),
                                   bundle.origin.z() + origin.z()}}}},
      {"mesh", "proxy.glb"},
      {"shaders", std::vector<std::string>(kWebShaderFiles.begin(), kWebShaderFiles.end())},
      {"layer", {{"width", lw}, {"height", lh}}},
      {"auto_alpha", best_auto_alpha},
      {"blend", {{"k", blend.k}, {"occlusion", blend.occlusion}, {"depth_epsilon", blend.depth_epsilon},
                 {"border_fade", blend.border_fade}, {"fallback", static_cast<int>(blend.fallback)}}},
      {"depth_far", depth_far},
      {"download_bytes", download},
      {"views", views},
      {"test_cameras", tests},
      {"export", {{"texture_size", report.chosen.texture_size}, {"view_stride", report.chosen.view_stride},
                  {"jpeg_quality", report.chosen.jpeg_quality}, {"views", kept.size()},
                  {"bundle_views", bundle.views.size()}, {"mesh_faces", report.mesh_faces},
                  {"bundle_mesh_faces", report.bundle_mesh_faces},
                  {"gpu_mib", report.chosen.gpu_bytes / (1024.0 * 1024.0)}, {"psnr_db", report.chosen.psnr_db},
                  {"full_psnr_db", report.full_psnr_db}, {"vs_full_psnr_db", report.chosen_vs_full_psnr_db},
                  {"scored_against", report.scored_against}}}};
  WriteFileAtomically(staging / "lumigraph.json", scene.dump(1) + "\n");
  double folder = 0.0;
  for (const auto& entry : fs::recursive_directory_iterator(staging)) {
    if (entry.is_regular_file()) folder += static_cast<double>(entry.file_size());
  }
  report.chosen.download_bytes = folder;
  if (folder > budget.download_bytes) {
    throw Error(StrCat("--budget-mb ", options.budget_mb, ": the export came to ", Fixed(folder / 1e6, 2),
                       " MB, over the budget (the estimate was low); try a smaller budget"));
  }
  out.Commit();
  return report;
}

std::string FormatWebExportReport(const WebExportReport& r) {
  std::string text = StrCat("settings measured (held-out PSNR against ", r.scored_against, "):\n");
  for (const WebSetting& s : r.measured) {
    text += StrCat("  ", DescribeWebSetting(s, r.bundle_views), ": ", Fixed(s.psnr_db, 2), " dB, ",
                   Fixed(s.download_bytes / 1e6, 2), " MB, ", Fixed(s.gpu_bytes / (1024.0 * 1024.0), 1), " MiB GPU\n");
  }
  text += StrCat("chosen: ", DescribeWebSetting(r.chosen, r.bundle_views), "\n");
  text += StrCat("  download ", Fixed(r.chosen.download_bytes / 1e6, 2), " MB, GPU ",
                 Fixed(r.chosen.gpu_bytes / (1024.0 * 1024.0), 1), " MiB, layers ", r.layer_width, "x", r.layer_height,
                 "\n");
  text += StrCat("  proxy ", r.mesh_faces, " faces", r.mesh_faces < r.bundle_mesh_faces ? StrCat(" (simplified from ", r.bundle_mesh_faces, ")") : std::string(), "\n");
  text += StrCat("  held-out PSNR ", Fixed(r.chosen.psnr_db, 2), " dB (the full bundle: ", Fixed(r.full_psnr_db, 2),
                 " dB); against the full bundle's renders ", Fixed(r.chosen_vs_full_psnr_db, 2), " dB\n");
  text += StrCat("written: ", r.output.string(), "  (preview: ulr export-web ... --serve, or python3 -m http.server ",
                 "--bind 127.0.0.1 --directory ", r.output.string(), ")\n");
  return text;
}

void ServeFolder(const fs::path& folder, int port) {
  if (port < 1 || port > 65535) throw Error("--port: 1..65535");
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
