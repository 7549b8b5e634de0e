// The commands that read a bundle: info, preview, render, eval, bench, view, export-web.
#include <ostream>

#include "io/core/error.h"
#include "pipeline/cli/blend_options.h"
#include "pipeline/cli/command.h"
#include "pipeline/eval/bench.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/pose_comparison.h"
#include "pipeline/show/bundle_info.h"
#include "pipeline/show/preview.h"
#include "pipeline/show/render_command.h"
#include "pipeline/show/viewer.h"
#include "pipeline/web/web_export.h"

namespace ulr::cli {
namespace {

void AddInfo(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<InfoOptions>(
      app, commands, "info",
      "Validate a lumigraph bundle and print its views, image sizes, mesh, bounds and "
      "the GPU memory its views need at 512/1024/2048 px.",
      [](const InfoOptions& o, std::ostream& out) { out << RunInfo(o); });
  InfoOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_flag("--json", o.json, "Print JSON instead of text");
}

void AddPreview(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<PreviewOptions>(
      app, commands, "preview",
      "Write a turntable of preview images of a bundle: its mesh, textured from the "
      "nearest source photo (a check that cameras, mesh and photos agree).",
      [](const PreviewOptions& o, std::ostream& out) { out << FormatPreviewSummary(RunPreview(o)); });
  PreviewOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("output", o.output, "Output directory for the frames (must not exist, unless --force)")
      ->required();
  cmd->add_option("--frames", o.frames, "Frames in the turntable")->capture_default_str();
  cmd->add_option("--width", o.width, "Frame width in pixels")->capture_default_str();
  cmd->add_option("--height", o.height, "Frame height in pixels")->capture_default_str();
  cmd->add_option("--elevation", o.elevation_deg, "Orbit elevation in degrees")->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an existing preview directory");
}

void AddRender(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<RenderOptions>(
      app, commands, "render",
      "Render the lumigraph headless (EGL, no display) into image files; prints ms per frame.",
      [](const RenderOptions& o, std::ostream& out) { out << FormatRenderSummary(RunRender(o)); });
  RenderOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("output", o.output, "Output directory (must not exist, unless --force)")->required();
  cmd->add_option("--cameras", o.cameras,
                  "views (the bundle's own), heldout, orbit, a camera path (.json, as `ulr view` records), or a COLMAP model directory (PINHOLE)")
      ->capture_default_str();
  cmd->add_option("--frames", o.frames, "Orbit: frames per turn")->capture_default_str();
  cmd->add_option("--width", o.width, "Orbit: frame width")->capture_default_str();
  cmd->add_option("--height", o.height, "Orbit: frame height")->capture_default_str();
  cmd->add_option("--elevation", o.elevation_deg, "Orbit: elevation in degrees")->capture_default_str();
  cmd->add_option("--format", o.format, "png (sRGB) or exr (linear float)")->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an earlier `ulr render` output");
  AddBlendOptions(cmd, o.blend, o.load);
}

void AddEval(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<EvalOptions>(
      app, commands, "eval",
      "Render at held-out views and score against reference photos (PSNR, SSIM inside masks).",
      [](const EvalOptions& o, std::ostream& out) {
        out << (o.poses.empty() ? FormatEvalReport(RunEval(o)) : FormatGeometryComparison(RunGeometryComparison(o)));
      });
  EvalOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("--reference", o.reference,
                  "Directory with colmap/ (PINHOLE cameras), images/, masks/ (e.g. ulr synth's OUT/test); "
                  "default: the bundle's held-out views");
  cmd->add_option("--json", o.json, "Also write the scores as JSON to this file");
  cmd->add_option("--pictures", o.pictures,
                  "Write reference | render | error pictures into this directory");
  cmd->add_flag("--force", o.force, "Replace an earlier eval report (--json) or pictures directory (nothing else)");
  cmd->add_option("--poses", o.poses,
                  "Instead of rendering: compare the bundle's camera poses with a reference bundle or "
                  "COLMAP model (by image name) after a similarity alignment; a reference bundle's mesh with "
                  "the proxy (chamfer, and per view the share of the mask whose proxy depth is wrong, at the "
                  "--reference views in the reference's frame or else the bundle's held-out views)");
  cmd->add_option("--align-to", o.align_to,
                  "The --reference views are in this bundle's or COLMAP model's frame (e.g. ulr synth's OUT/bundle "
                  "for OUT/test): carry them into the bundle's by the similarity that aligns the cameras");
  AddBlendOptions(cmd, o.blend, o.load);
}

void AddBench(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<BenchOptions>(
      app, commands, "bench",
      "Speed against error: render the held-out views under the settings that trade one for the "
      "other; a table (stdout), JSON and an SVG plot with the Pareto front.",
      [](const BenchOptions& o, std::ostream& out) {
        const BenchReport report = RunBench(o);
        out << FormatBenchReport(report);
        if ((o.budget_ms > 0 || o.budget_mb > 0) && report.picked < 0) {
          throw Error("bench: no setting fits --budget-ms / --budget-mb");
        }
      });
  BenchOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("--reference", o.reference,
                  "Reference views as for `ulr eval` (default: the bundle's held-out views)");
  cmd->add_option("--json", o.json, "Also write the table as JSON to this file");
  cmd->add_option("--plot", o.plot, "Write ms per frame against PSNR as SVG to this file");
  cmd->add_flag("--force", o.force, "Replace an existing --json or --plot file");
  cmd->add_option("--budgets", o.budgets, "Dropped-weight budgets to sweep")->capture_default_str();
  cmd->add_option("--texture-scales", o.texture_scales, "Texture sizes to sweep, as shares of --texture-size (1: none)")
      ->capture_default_str();
  cmd->add_option("--output-scales", o.output_scales, "Output sizes to sweep, as shares of the views' size (1: none)")
      ->capture_default_str();
  cmd->add_option("--view-strides", o.view_strides, "Every Nth view, to sweep (1: none)")->capture_default_str();
  cmd->add_option("--modes", o.modes, "Also sweep the blend modes (1) or not (0)")->capture_default_str();
  cmd->add_option("--repeats", o.repeats, "Time each setting's frames this often; the fastest counts")
      ->capture_default_str();
  cmd->add_option("--budget-ms", o.budget_ms,
                  "Name the best setting within this many ms per frame, as a `ulr render` command line");
  cmd->add_option("--budget-mb", o.budget_mb, "... and within this GPU memory, MiB");
  AddBlendOptions(cmd, o.blend, o.load);
}

void AddView(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<ViewerOptions>(
      app, commands, "view",
      "Interactive lumigraph viewer (needs a display). Mouse: left drag orbit, right drag "
      "pan, wheel zoom. Keys: M mode, O occlusion, +/- alpha, 0 auto alpha, B dropped-weight budget, "
      "N nearest source view, F frusta, S screenshot, R record path, Q quit. Status on screen and "
      "in the title bar; while the camera moves, frames are drawn smaller to hold --target-fps.",
      [](const ViewerOptions& o, std::ostream&) { RunViewer(o); });
  ViewerOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("--width", o.width, "Window width")->capture_default_str();
  cmd->add_option("--height", o.height, "Window height")->capture_default_str();
  cmd->add_option("--play", o.play, "Replay a camera path (.json)");
  cmd->add_option("--record", o.record, "Where R saves the recorded camera path")
      ->capture_default_str();
  cmd->add_option("--screenshot", o.screenshot, "Where S (and --exit) saves a screenshot");
  cmd->add_flag("--exit", o.exit_after_play,
                "With --play: quit after the last frame, saving the screenshot");
  cmd->add_flag("--frusta", o.frusta, "Show the source cameras");
  cmd->add_option("--target-fps", o.target_fps,
                  "While the camera moves, draw smaller to hold this frame rate (0: always full size)")
      ->capture_default_str();
  cmd->add_option("--orbit-frames", o.orbit_frames,
                  "Orbit this many frames as a drag would, print the frame rate while moving, and quit");
  AddBlendOptions(cmd, o.blend, o.load);
}

void AddExportWeb(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<WebExportOptions>(
      app, commands, "export-web",
      "Write the lumigraph as a static web page (WebGL2) any web server can host, sized to a "
      "download and GPU-memory budget by held-out PSNR.",
      [](const WebExportOptions& o, std::ostream& out) {
        const WebExportReport report = RunWebExport(o);
        out << FormatWebExportReport(report) << std::flush;
        if (o.serve) ServeFolder(report.output, o.port);
      });
  WebExportOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("output", o.output, "Folder to create (index.html and what it loads)")->required();
  cmd->add_flag("--force", o.force, "Replace an earlier `ulr export-web` output");
  cmd->add_option("--budget-mb", o.budget_mb, "Download budget, megabytes (10^6 bytes)")->capture_default_str();
  cmd->add_option("--gpu-memory", o.gpu_memory_mb, "GPU memory the page may take, MiB")->capture_default_str();
  cmd->add_option("--max-texture-size", o.max_texture_size, "Largest side of a view the budget may choose")
      ->capture_default_str();
  cmd->add_option("--texture-size", o.texture_size, "Use this texture size (default: the budget chooses)");
  cmd->add_option("--view-stride", o.view_stride, "Keep every Nth view (default: the budget chooses)");
  cmd->add_option("--jpeg-quality", o.jpeg_quality, "Use this JPEG quality, 1..100 (default: the budget chooses)");
  cmd->add_flag("--serve", o.serve, "Then serve the folder on http://127.0.0.1:PORT/ (this machine only) until Ctrl-C");
  cmd->add_option("--port", o.port, "Port for --serve")->capture_default_str();
}

}  // namespace

void AddShowCommands(CLI::App& app, Commands& commands) {
  AddInfo(app, commands);
  AddPreview(app, commands);
  AddRender(app, commands);
  AddEval(app, commands);
  AddBench(app, commands);
  AddView(app, commands);
  AddExportWeb(app, commands);
}

}  // namespace ulr::cli
