#include "pipeline/show/render_command.h"

#include <cmath>

#include <chrono>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/paths.h"
#include "pipeline/progress.h"
#include "pipeline/show/view_cameras.h"
#include "render/context/headless_context.h"

namespace ulr {

BlendMode ParseBlendMode(const std::string& name) {
  if (name == "improved" || name == "ulr") return BlendMode::kImproved;
  if (name == "buehler") return BlendMode::kBuehler;
  if (name == "diffuse") return BlendMode::kDiffuse;
  throw Error(StrCat("--mode: unknown blending mode '", name, "' (improved, buehler, diffuse)"));
}

std::string BlendModeName(BlendMode mode) {
  switch (mode) {
    case BlendMode::kImproved: return "improved";
    case BlendMode::kBuehler: return "buehler";
    case BlendMode::kDiffuse: return "diffuse";
  }
  return "?";
}

Fallback ParseFallback(const std::string& name) {
  if (name == "nearest") return Fallback::kNearestView;
  if (name == "mesh") return Fallback::kMeshColor;
  if (name == "transparent") return Fallback::kTransparent;
  throw Error(StrCat("--fallback: unknown '", name, "' (nearest, mesh, transparent)"));
}

void CheckBlendOptions(const BlendSettings& blend, const LumigraphLoadOptions& load) {
  // Written as !(in range), so that NaN fails too.
  if (blend.alpha != 0.0 && !(blend.alpha >= 1.0 && blend.alpha <= 1e4)) {
    throw Error("--alpha: must be in [1, 10000] (or 0 for automatic)");
  }
  if (blend.k < 1 || blend.k > 16) throw Error("--k: must be 1..16");
  if (!(blend.depth_epsilon >= 0.0 && blend.depth_epsilon <= 0.5)) {
    throw Error(StrCat("--depth-tolerance: must be in [0, 0.5] (a share of the depth), not ", blend.depth_epsilon));
  }
  if (!(blend.border_fade >= 0.0 && blend.border_fade <= 0.5)) {
    throw Error(StrCat("--border-fade: must be in [0, 0.5] (a share of the view's short side), not ", blend.border_fade));
  }
  if (!(blend.max_dropped_weight >= 0.0 && blend.max_dropped_weight <= 0.5)) {
    throw Error(StrCat("--max-dropped-weight: must be in [0, 0.5] (a share of a pixel's weight), not ",
                       blend.max_dropped_weight));
  }
  if (blend.selection_tile != 0 && (blend.selection_tile < 4 || blend.selection_tile > 256)) {
    throw Error(StrCat("--selection-tile: must be 0 (no selection) or 4..256 pixels, not ", blend.selection_tile));
  }
  if (load.texture_size < 16 || load.texture_size > 16384) throw Error("--texture-size: 16..16384");
  if (load.view_stride < 1 || load.view_stride > 1000) throw Error("--view-stride: 1..1000");
  if (!(load.gpu_memory_mib > 0 && std::isfinite(load.gpu_memory_mib))) {
    throw Error("--gpu-memory: must be a finite number of MiB above 0");
  }
}

void RenderOptions::Check() const {
  if (frames < 1 || frames > 3600) throw Error("--frames: must be 1..3600");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw Error("--width/--height: must be 16..8192 pixels");
  }
  if (!(std::abs(elevation_deg) < 90.0)) throw Error("--elevation: must be in (-90, 90) degrees");
  if (format != "png" && format != "exr") throw Error("--format: png or exr");
  CheckBlendOptions(blend, load);
}

RenderSummary RunRender(const RenderOptions& options) {
  options.Check();
  const bool cameras_from_file = options.cameras != "views" && options.cameras != "heldout" && options.cameras != "orbit";
  ThrowIfMisplaced({{"the output", options.output}},
                   {{"the bundle", options.bundle}, {"--cameras", cameras_from_file ? options.cameras : ""}});
  const Bundle bundle = ReadBundle(options.bundle);
  const std::vector<NamedCamera> cameras = SelectCameras(
      bundle, options.cameras, options.frames, options.width, options.height, options.elevation_deg);
  AtomicDirectory out(options.output, {options.force, {"render.json"}});
  HeadlessContext context;
  LumigraphRenderer renderer(bundle, options.bundle, options.load);

  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  Progress progress("render: frames", cameras.size());
  double seconds = 0.0;
  for (const NamedCamera& c : cameras) {
    const auto start = std::chrono::steady_clock::now();
    const Image rgba = renderer.Render(c.camera, c.cam_from_local, options.blend);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    seconds += ms / 1000.0;
    const std::string file = c.name + "." + options.format;
    if (options.format == "exr") {
      WriteImage(out.staging() / file, rgba, PixelDepth::kFloat32);
    } else {
      WriteImage(out.staging() / file, EncodeSrgb(rgba));
    }
    frames.push_back({{"file", file}, {"ms", ms}});
    progress.Advance();
  }
  RenderSummary summary;
  summary.output = out.destination();
  summary.frames = static_cast<int>(cameras.size());
  summary.ms_per_frame = 1000.0 * seconds / static_cast<double>(cameras.size());
  summary.alpha = options.blend.alpha > 0 ? options.blend.alpha : renderer.auto_alpha();
  summary.texture_size = renderer.texture_size();
  summary.gpu_mib = renderer.gpu_memory().total_bytes() / (1024.0 * 1024.0);
  summary.gl_description = context.Description();
  const nlohmann::ordered_json report = {{"bundle", options.bundle.string()},
                                         {"cameras", options.cameras},
                                         {"mode", BlendModeName(options.blend.mode)},
                                         {"alpha", summary.alpha},
                                         {"occlusion", options.blend.occlusion},
                                         {"texture_size", summary.texture_size},
                                         {"view_stride", options.load.view_stride},
                                         {"max_dropped_weight", options.blend.max_dropped_weight},
                                         {"selection_tile", options.blend.selection_tile},
                                         {"gpu_mib", summary.gpu_mib},
                                         {"ms_per_frame", summary.ms_per_frame},
                                         {"opengl", summary.gl_description},
                                         {"frames", frames}};
  WriteFileAtomically(out.staging() / "render.json", report.dump(2) + "\n");
  out.Commit();
  return summary;
}

}  // namespace ulr
