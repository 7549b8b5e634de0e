#include "pipeline/show/render_command.h"

#include <sstream>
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

void RenderOptions::Check() const {
  if (frames < 1 || frames > 3600) throw Error("--frames: must be 1..3600");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw Error("--width/--height: must be 16..8192 pixels");
  }
  if (!(std::abs(elevation_deg) < 90.0)) throw Error("--elevation: must be in (-90, 90) degrees");
  if (format != "png" && format != "exr") throw Error("--format: png or exr");
  blend.Check();
  load.Check();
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

std::string FormatRenderSummary(const RenderSummary& s) {
  std::ostringstream out;
  out << "wrote " << s.frames << " frames to " << s.output.string() << ": " << s.ms_per_frame
      << " ms per frame, alpha " << s.alpha << ", textures " << s.texture_size << " px (" << s.gpu_mib << " MiB); "
      << s.gl_description << "\n";
  return out.str();
}

}  // namespace ulr
