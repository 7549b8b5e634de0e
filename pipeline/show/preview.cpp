#include "pipeline/show/preview.h"

#include <sstream>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/paths.h"
#include "io/geometry/orbit.h"
#include "io/image/image.h"
#include "pipeline/progress.h"
#include "render/context/headless_context.h"
#include "render/preview/nearest_view_renderer.h"

namespace ulr {

void PreviewOptions::Check() const {
  if (frames < 1 || frames > 3600) throw Error("--frames: must be 1..3600");
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw Error("--width/--height: must be 16..8192 pixels");
  }
  if (!(std::abs(elevation_deg) < 90.0)) throw Error("--elevation: must be in (-90, 90) degrees");
}

PreviewSummary RunPreview(const PreviewOptions& options) {
  options.Check();
  ThrowIfMisplaced({{"the output", options.output}}, {{"the bundle", options.bundle}});
  const Bundle bundle = ReadBundle(options.bundle);
  AtomicDirectory out(options.output, {options.force, {"preview.json"}});
  HeadlessContext context;
  NearestViewRenderer renderer(bundle, options.bundle);

  nlohmann::json frames = nlohmann::json::array();
  Progress progress("preview: frames", static_cast<size_t>(options.frames));
  double render_seconds = 0.0;
  for (int i = 0; i < options.frames; ++i) {
    const OrbitCamera orbit = MakeOrbitCamera(bundle.scene, 360.0 * i / options.frames,
                                              options.elevation_deg, options.width, options.height);
    const auto start = std::chrono::steady_clock::now();
    const Image rgba = renderer.Render(orbit.camera, orbit.cam_from_local);
    render_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Image frame = EncodeSrgb(rgba);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", i);
    WriteImage(out.staging() / name, frame);
    frames.push_back({{"file", name},
                      {"azimuth_deg", 360.0 * i / options.frames},
                      {"source_view", bundle.views[renderer.NearestView(orbit.cam_from_local)].name}});
    progress.Advance();
  }
  {
    WriteFileAtomically(out.staging() / "preview.json",
                        nlohmann::json{{"bundle", options.bundle.string()},
                                       {"elevation_deg", options.elevation_deg},
                                       {"frames", frames}}
                                .dump(2) +
                            "\n");
  }
  PreviewSummary summary{out.destination(), options.frames,
                         1000.0 * render_seconds / options.frames, context.Description()};
  out.Commit();
  return summary;
}

std::string FormatPreviewSummary(const PreviewSummary& s) {
  std::ostringstream out;
  out << "wrote " << s.frames << " frames to " << s.output.string() << " (" << s.ms_per_frame << " ms per frame; "
      << s.gl_description << ")\n";
  return out.str();
}

}  // namespace ulr
