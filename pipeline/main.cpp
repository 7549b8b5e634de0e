// The `ulr` command: one thin parse-then-call function per subcommand. Library errors
// arrive as ulr::Error and are reported once, here.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/image/image.h"
#include "pipeline/eval/bench.h"
#include "pipeline/web/web_export.h"
#include "pipeline/eval/eval.h"
#include "pipeline/eval/pose_comparison.h"
#include "pipeline/import/import_colmap.h"
#include "pipeline/import/import_psz.h"
#include "pipeline/interrupt.h"
#include "pipeline/progress.h"
#include "pipeline/reconstruct/reconstruct.h"
#include "pipeline/show/bundle_info.h"
#include "pipeline/show/preview.h"
#include "pipeline/show/render_command.h"
#include "pipeline/show/viewer.h"
#include "pipeline/synth/synth.h"

namespace {

using ulr::StrCat;

void AddSynthCommand(CLI::App& app, ulr::SynthOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "synth", "Synthesize a captured scene with exact ground truth: photos, cameras, mesh, "
               "the ground-truth lumigraph bundle and held-out test views.");
  cmd->add_option("output", o.output, "Output directory (must not exist, unless --force)")
      ->required();
  cmd->add_option("--preset", o.preset,
                  "Capture preset: paper (132 photos, 1024x768, Berrier et al.'s rings), ci (66, "
                  "320x240), sparse (12, 256x192), dense (297, 320x240), tiny (9, 128x96), large (24, 4000x3000)")
      ->capture_default_str();
  cmd->add_option("--object", o.object,
                  "Object: jug (glossy bronze, handle, concave), stone (matte) or bowl (a thin glossy shell with a "
                  "wavy rim on a stand the masks leave out)")
      ->capture_default_str();
  cmd->add_option("--mode", o.mode,
                  "orbit: camera moves, lights fixed (a true light field); turntable: object "
                  "turns, lights stay with the camera")
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed for texture, test views, noise, exposure")
      ->capture_default_str();
  cmd->add_option("--width", o.width, "Photo width in pixels (0: preset's)")->capture_default_str();
  cmd->add_option("--height", o.height, "Photo height in pixels (0: keep the preset's aspect)")
      ->capture_default_str();
  cmd->add_option("--supersampling", o.supersampling,
                  "Anti-aliasing samples per pixel along each axis (0: preset's)")
      ->capture_default_str();
  cmd->add_option("--test-views", o.test_views, "Held-out test views (-1: preset's)")
      ->capture_default_str();
  cmd->add_option("--distortion", o.distortion,
                  "Lens distortion applied to the photos: none, simple_radial, radial, opencv, "
                  "full_opencv (COLMAP models)")
      ->capture_default_str();
  cmd->add_option("--distortion-strength", o.distortion_strength,
                  "Scale of the lens's built-in coefficients (k1 = -0.08 at 1)")
      ->capture_default_str();
  cmd->add_option("--noise", o.noise, "Sensor noise sigma in linear units (0: none)")
      ->capture_default_str();
  cmd->add_option("--exposure-jitter", o.exposure_jitter,
                  "Per-photo exposure change, standard deviation in EV (0: none)")
      ->capture_default_str();
  cmd->add_option("--background", o.background, "black, white or cluttered")->capture_default_str();
  cmd->add_option("--format", o.image_format, "Photo file format: png or jpg")->capture_default_str();
  cmd->add_option("--photo-masks", o.photo_masks,
                  "Masks in photo_masks/: exact, realistic (off by pixels, wobbling, one in ten cut into the "
                  "object, as hand-drawn masks are) or none")
      ->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an existing output of `ulr synth`");
}

struct InfoArgs {
  std::filesystem::path bundle;
  bool json = false;
};

void AddInfoCommand(CLI::App& app, InfoArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "info", "Validate a lumigraph bundle and print its views, image sizes, mesh, bounds and "
              "the GPU memory its views need at 512/1024/2048 px.");
  cmd->add_option("bundle", a.bundle, "Bundle directory")->required();
  cmd->add_flag("--json", a.json, "Print JSON instead of text");
}

void AddPreviewCommand(CLI::App& app, ulr::PreviewOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "preview", "Write a turntable of preview images of a bundle: its mesh, textured from the "
                 "nearest source photo (a check that cameras, mesh and photos agree).");
  cmd->add_option("bundle", o.bundle, "Bundle directory")->required();
  cmd->add_option("output", o.output, "Output directory for the frames (must not exist, unless --force)")
      ->required();
  cmd->add_option("--frames", o.frames, "Frames in the turntable")->capture_default_str();
  cmd->add_option("--width", o.width, "Frame width in pixels")->capture_default_str();
  cmd->add_option("--height", o.height, "Frame height in pixels")->capture_default_str();
  cmd->add_option("--elevation", o.elevation_deg, "Orbit elevation in degrees")->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an existing preview directory");
}

// The blending and GPU options `ulr render` and `ulr eval` share; names are parsed
// into the typed settings after the command line is read.
struct BlendArgs {
  std::string mode = "improved";
  std::string fallback = "nearest";
  bool no_occlusion = false;
  void Apply(ulr::BlendSettings& blend) const {
    blend.mode = ulr::ParseBlendMode(mode);
    blend.fallback = ulr::ParseFallback(fallback);
    blend.occlusion = !no_occlusion;
  }
};

void AddBlendOptions(CLI::App* cmd, BlendArgs& args, ulr::BlendSettings& blend,
                     ulr::LumigraphLoadOptions& load) {
  cmd->add_option("--mode", args.mode,
                  "Blending: improved (Berrier et al., all views), buehler (k nearest, Buehler et "
                  "al. 2001), diffuse (view-independent, like an exported texture)")
      ->capture_default_str();
  cmd->add_option("--alpha", blend.alpha,
                  "Exponent of the improved weight, 1..10000; 0 = from the capture's angular density")
      ->capture_default_str();
  cmd->add_option("--k", blend.k, "Views per pixel for --mode buehler (1..16)")->capture_default_str();
  cmd->add_flag("--no-occlusion", args.no_occlusion, "Skip the per-view depth test");
  cmd->add_option("--depth-tolerance", blend.depth_epsilon,
                  "Relative depth tolerance of the occlusion test (slope adds to it)")
      ->capture_default_str();
  cmd->add_option("--border-fade", blend.border_fade,
                  "Fade width at each view's image border, fraction of its short side")
      ->capture_default_str();
  cmd->add_option("--fallback", args.fallback,
                  "Where no view has weight: nearest (unoccluded view), mesh (grey proxy), transparent")
      ->capture_default_str();
  cmd->add_option("--max-dropped-weight", blend.max_dropped_weight,
                  "View selection's budget: the largest share of a pixel's weight the views dropped "
                  "from its tile may carry (a colour moves by at most this); 0 = exact")
      ->capture_default_str();
  cmd->add_option("--selection-tile", blend.selection_tile,
                  "Output pixels per side of a view-selection tile; 0 = no selection (every pixel "
                  "blends every view)")
      ->capture_default_str();
  cmd->add_option("--texture-size", load.texture_size, "Longest side of each view on the GPU, pixels")
      ->capture_default_str();
  cmd->add_option("--view-stride", load.view_stride, "Use every Nth of the bundle's views (1 = all)")
      ->capture_default_str();
  cmd->add_option("--gpu-memory", load.gpu_memory_mib,
                  "GPU memory budget for views and depth maps, MiB (texture size shrinks to fit)")
      ->capture_default_str();
}

void AddRenderCommand(CLI::App& app, ulr::RenderOptions& o, BlendArgs& blend) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Render the lumigraph headless (EGL, no display) into image files; prints ms per frame.");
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
  AddBlendOptions(cmd, blend, o.blend, o.load);
}

struct EvalArgs {
  ulr::EvalOptions options;
  BlendArgs blend;
};

void AddEvalCommand(CLI::App& app, EvalArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "eval", "Render at held-out views and score against reference photos (PSNR, SSIM inside masks).");
  cmd->add_option("bundle", a.options.bundle, "Bundle directory")->required();
  cmd->add_option("--reference", a.options.reference,
                  "Directory with colmap/ (PINHOLE cameras), images/, masks/ (e.g. ulr synth's OUT/test); "
                  "default: the bundle's held-out views");
  cmd->add_option("--json", a.options.json, "Also write the scores as JSON to this file");
  cmd->add_option("--pictures", a.options.pictures,
                  "Write reference | render | error pictures into this directory");
  cmd->add_flag("--force", a.options.force, "Replace an earlier eval report (--json) or pictures directory (nothing else)");
  cmd->add_option("--poses", a.options.poses,
                  "Instead of rendering: compare the bundle's camera poses with a reference bundle or "
                  "COLMAP model (by image name) after a similarity alignment; a reference bundle's mesh with "
                  "the proxy (chamfer, and per view the share of the mask whose proxy depth is wrong, at the "
                  "--reference views in the reference's frame or else the bundle's held-out views)");
  cmd->add_option("--align-to", a.options.align_to,
                  "The --reference views are in this bundle's or COLMAP model's frame (e.g. ulr synth's OUT/bundle "
                  "for OUT/test): carry them into the bundle's by the similarity that aligns the cameras");
  AddBlendOptions(cmd, a.blend, a.options.blend, a.options.load);
}

struct BenchArgs {
  ulr::BenchOptions options;
  BlendArgs blend;
};

void AddBenchCommand(CLI::App& app, BenchArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "bench", "Speed against error: render the held-out views under the settings that trade one for the "
               "other; a table (stdout), JSON and an SVG plot with the Pareto front.");
  cmd->add_option("bundle", a.options.bundle, "Bundle directory")->required();
  cmd->add_option("--reference", a.options.reference,
                  "Reference views as for `ulr eval` (default: the bundle's held-out views)");
  cmd->add_option("--json", a.options.json, "Also write the table as JSON to this file");
  cmd->add_option("--plot", a.options.plot, "Write ms per frame against PSNR as SVG to this file");
  cmd->add_flag("--force", a.options.force, "Replace an existing --json or --plot file");
  cmd->add_option("--budgets", a.options.budgets, "Dropped-weight budgets to sweep")->capture_default_str();
  cmd->add_option("--texture-scales", a.options.texture_scales, "Texture sizes to sweep, as shares of --texture-size (1: none)")
      ->capture_default_str();
  cmd->add_option("--output-scales", a.options.output_scales, "Output sizes to sweep, as shares of the views' size (1: none)")
      ->capture_default_str();
  cmd->add_option("--view-strides", a.options.view_strides, "Every Nth view, to sweep (1: none)")->capture_default_str();
  cmd->add_option("--modes", a.options.modes, "Also sweep the blend modes (1) or not (0)")->capture_default_str();
  cmd->add_option("--repeats", a.options.repeats, "Time each setting's frames this often; the fastest counts")
      ->capture_default_str();
  cmd->add_option("--budget-ms", a.options.budget_ms,
                  "Name the best setting within this many ms per frame, as a `ulr render` command line");
  cmd->add_option("--budget-mb", a.options.budget_mb, "... and within this GPU memory, MiB");
  AddBlendOptions(cmd, a.blend, a.options.blend, a.options.load);
}

struct ExportWebArgs {
  ulr::WebExportOptions options;
  bool serve = false;  // preview the folder on 127.0.0.1 once written
  int port = 8000;
};

void AddExportWebCommand(CLI::App& app, ExportWebArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "export-web", "Write the lumigraph as a static web page (WebGL2) any web server can host, sized to a "
                    "download and GPU-memory budget by held-out PSNR.");
  cmd->add_option("bundle", a.options.bundle, "Bundle directory")->required();
  cmd->add_option("output", a.options.output, "Folder to create (index.html and what it loads)")->required();
  cmd->add_flag("--force", a.options.force, "Replace an earlier `ulr export-web` output");
  cmd->add_option("--budget-mb", a.options.budget_mb, "Download budget, megabytes (10^6 bytes)")->capture_default_str();
  cmd->add_option("--gpu-memory", a.options.gpu_memory_mb, "GPU memory the page may take, MiB")->capture_default_str();
  cmd->add_option("--max-texture-size", a.options.max_texture_size, "Largest side of a view the budget may choose")
      ->capture_default_str();
  cmd->add_option("--texture-size", a.options.texture_size, "Use this texture size (default: the budget chooses)");
  cmd->add_option("--view-stride", a.options.view_stride, "Keep every Nth view (default: the budget chooses)");
  cmd->add_option("--jpeg-quality", a.options.jpeg_quality, "Use this JPEG quality, 1..100 (default: the budget chooses)");
  cmd->add_flag("--serve", a.serve, "Then serve the folder on http://127.0.0.1:PORT/ (this machine only) until Ctrl-C");
  cmd->add_option("--port", a.port, "Port for --serve")->capture_default_str();
}

struct ViewArgs {
  ulr::ViewerOptions options;
  BlendArgs blend;
};

void AddViewCommand(CLI::App& app, ViewArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "view", "Interactive lumigraph viewer (needs a display). Mouse: left drag orbit, right drag "
              "pan, wheel zoom. Keys: M mode, O occlusion, +/- alpha, 0 auto alpha, B dropped-weight budget, "
              "N nearest source view, F frusta, S screenshot, R record path, Q quit. Status on screen and "
              "in the title bar; while the camera moves, frames are drawn smaller to hold --target-fps.");
  cmd->add_option("bundle", a.options.bundle, "Bundle directory")->required();
  cmd->add_option("--width", a.options.width, "Window width")->capture_default_str();
  cmd->add_option("--height", a.options.height, "Window height")->capture_default_str();
  cmd->add_option("--play", a.options.play, "Replay a camera path (.json)");
  cmd->add_option("--record", a.options.record, "Where R saves the recorded camera path")
      ->capture_default_str();
  cmd->add_option("--screenshot", a.options.screenshot, "Where S (and --exit) saves a screenshot");
  cmd->add_flag("--exit", a.options.exit_after_play,
                "With --play: quit after the last frame, saving the screenshot");
  cmd->add_flag("--frusta", a.options.frusta, "Show the source cameras");
  cmd->add_option("--target-fps", a.options.target_fps,
                  "While the camera moves, draw smaller to hold this frame rate (0: always full size)")
      ->capture_default_str();
  cmd->add_option("--orbit-frames", a.options.orbit_frames,
                  "Orbit this many frames as a drag would, print the frame rate while moving, and quit");
  AddBlendOptions(cmd, a.blend, a.options.blend, a.options.load);
}

void AddImportColmapCommand(CLI::App& app, ulr::ImportColmapOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "import-colmap", "Make a lumigraph bundle from a COLMAP sparse model, its photos and a proxy "
                       "mesh: photos undistorted to pinhole with exact maps, everything re-centred.");
  cmd->add_option("sparse", o.sparse, "COLMAP model directory (cameras, images: .bin or .txt)")->required();
  cmd->add_option("output", o.output, "Bundle directory to create (must not exist, unless --force)")
      ->required();
  cmd->add_option("--images", o.images, "Folder of the photos, named as in the model")->required();
  cmd->add_option("--mesh", o.mesh, "Proxy mesh (PLY) in the model's frame")->required();
  cmd->add_option("--masks", o.masks,
                  "Object masks (white = object): NAME.png (COLMAP's layout), NAME, STEM.png/.jpg/... or STEM_mask.*");
  cmd->add_option("--holdout-every", o.holdout_every,
                  "Hold out every Nth photo for `ulr eval` (0: none)")->capture_default_str();
  cmd->add_option("--max-size", o.max_size, "Longest side of undistorted images (0: keep)")
      ->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an existing bundle");
}

// The surface a proxy from sparse points takes (proxy/sparse_proxy.h), for reconstruct
// and import-psz alike.
void AddSurfaceOption(CLI::App* cmd, std::string& surface) {
  cmd->add_option("--surface", surface,
                  "The proxy's surface from sparse points: auto (poisson and visibility both, keeping the one "
                  "that renders every 6th photo better from the others, by at least 0.2 dB; else poisson), "
                  "poisson (poisson_mesher over the points and the "
                  "visual hull's fill), visibility (where the free space the photos' rays prove ends: the points' "
                  "Delaunay tetrahedra cut by their rays, within the hull; for thin shells and polished surfaces "
                  "with few points) or visibility-poisson (Poisson, with that cut's surface where neither points "
                  "nor hull say anything)")
      ->check(CLI::IsMember({"auto", "poisson", "visibility", "visibility-poisson"}))
      ->capture_default_str();
}

void AddImportPszCommand(CLI::App& app, ulr::ImportPszOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "import-psz", "Make a lumigraph bundle from an Agisoft PhotoScan/Metashape project (.psz, .psx, or a "
                    "cameras.xml export): photos undistorted with Agisoft's exact lens model, poses in the chunk's "
                    "frame, masks from its masks.zip. The proxy, in this order: --mesh, the project's own model "
                    "(model.zip, the active one, simplified to --max-faces), its tie points, else points triangulated "
                    "from the photos with the imported cameras held fixed (COLMAP); points are meshed as reconstruct "
                    "meshes them (with masks: inside them, the visual hull, the floor), by Poisson; the summary says "
                    "which was used and why not the others.");
  cmd->add_option("project", o.project, "The .psz, .psx or cameras .xml")->required();
  cmd->add_option("output", o.output, "Bundle directory to create (must not exist, unless --force)")->required();
  cmd->add_option("--chunk", o.chunk, "Chunk id (-1, the default: the active chunk)");
  cmd->add_option("--photos", o.photos, "Also look for photos by file name in this folder");
  AddSurfaceOption(cmd, o.surface);
  cmd->add_option("--estimate-masks", o.estimate_masks,
                  "Without masks in the project and with a proxy from points: estimate object masks from the "
                  "photos (GrabCut seeded by the points where the cameras look, as reconstruct does) for the "
                  "visual hull and the bundle. auto: for triangulated points only (the project's tie points "
                  "make a proxy alone, and a scene that fills its photos loses by estimated masks); always; never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
  cmd->add_option("--mesh", o.mesh, "Proxy mesh (PLY) in chunk coordinates (default: the project's model, else "
                                    "its tie points)");
  cmd->add_option("--max-faces", o.max_faces, "The project's model is simplified to at most this many faces, and "
                                              "the error it made reported (0: keep it whole)")
      ->capture_default_str();
  cmd->add_option("--workspace", o.workspace, "Intermediate files (default: OUTPUT.workspace, removed at the end; "
                                              "a folder named here is kept)");
  cmd->add_flag("--allow-missing-photos", o.allow_missing_photos,
                "Import the cameras whose photos are found (else missing photos are an error)");
  cmd->add_option("--holdout-every", o.holdout_every, "Hold out every Nth camera for `ulr eval` (0: none)")
      ->capture_default_str();
  cmd->add_option("--max-size", o.max_size, "Longest side of undistorted images (0: keep)")->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an existing bundle");
}

void AddReconstructCommand(CLI::App& app, ulr::ReconstructOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "reconstruct", "Photos -> lumigraph bundle through COLMAP (CPU: SIFT on a working-size copy, planned "
                     "matching, mapper, a Poisson proxy from the sparse points), every input checked first, "
                     "resumable in a workspace.");
  cmd->add_option("photos", o.photos, "Folder of photos")->required();
  cmd->add_option("output", o.output, "Bundle directory to create (must not exist, unless --force)")->required();
  cmd->add_option("--workspace", o.workspace, "COLMAP's files and logs (default: OUTPUT.workspace)");
  cmd->add_option("--masks", o.masks, "Object masks (white = object), one per photo, named NAME.png (COLMAP's "
                                      "layout), like the photo, STEM.png/.jpg/... or STEM_mask.*; the proxy is built "
                                      "inside them and they go into the bundle (without: estimated from the photos)");
  cmd->add_flag("--mask-features", o.mask_features,
                "Also hide the background from feature extraction (turntable captures)");
  cmd->add_flag("!--no-mask-estimate", o.estimate_masks,
                "Without --masks: do not estimate object masks from the photos (GrabCut seeded by the sparse "
                "points where the cameras look); the proxy is then the sparse points alone and the bundle has "
                "no masks");
  cmd->add_flag("!--no-track-filter", o.filter_tracks,
                "Keep the mapper's tracks as they are (by default tracks on fewer than 3 photos, rays meeting "
                "at under 2 degrees and observations beyond 2x the RMS are dropped and the model adjusted again)");
  cmd->add_option("--mesh", o.mesh, "Your own proxy mesh (PLY) in the reconstruction's frame");
  cmd->add_option("--refine-seconds", o.refine_seconds,
                  "Time budget for moving the proxy to where the photos agree (kept only where photos left out "
                  "of the search agree better); 0: off")
      ->capture_default_str();
  cmd->add_option("--holdout-every", o.holdout_every, "Hold out every Nth photo for `ulr eval` (0: none)")
      ->capture_default_str();
  cmd->add_option("--threads", o.threads, "COLMAP threads (0: all cores)")->capture_default_str();
  cmd->add_option("--camera-model", o.camera_model,
                  "auto (SIMPLE_RADIAL, then OPENCV / FULL_OPENCV where the residuals need them) or a "
                  "COLMAP camera model for every camera")
      ->capture_default_str();
  cmd->add_option("--matcher", o.matcher,
                  "auto (exhaustive up to 25 photos, plan up to 150, else vocab-tree), exhaustive, plan (a "
                  "cheap first pass picks each photo's neighbours) or vocab-tree")
      ->capture_default_str();
  cmd->add_option("--working-size", o.working_size,
                  "Longest side SfM sees (SIFT on a downscaled copy; 0: 2000 px)")->capture_default_str();
  cmd->add_option("--max-size", o.max_size, "Longest side of the bundle's undistorted photos (0: keep)")
      ->capture_default_str();
  cmd->add_option("--proxy", o.proxy,
                  "Proxy points: auto (dense stereo where COLMAP has CUDA, else sparse), sparse or dense")
      ->capture_default_str();
  AddSurfaceOption(cmd, o.surface);
  cmd->add_option("--max-reprojection-error", o.max_reprojection_error,
                  "Pixels of the working size: the mapper drops observations beyond this")->capture_default_str();
  cmd->add_flag("--skip-bad-photos", o.skip_bad_photos,
                "Leave out photos that do not decode instead of stopping");
  cmd->add_flag("--force", o.force, "Replace an existing bundle");
}

}  // namespace

int main(int argc, char** argv) {
  ulr::InstallInterruptHandlers();
  CLI::App app{
      "ulr: photographs of an object -> an unstructured lumigraph, rendered so gloss and metal "
      "look as they did in the room."};
  app.require_subcommand(1);
  app.fallthrough();  // -q works after the subcommand too
  app.set_version_flag("--version", std::string("ulr ") + ULR_VERSION);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress on stderr");
  double max_image_megapixels = 0;
  app.add_option("--max-image-megapixels", max_image_megapixels,
                 "Refuse images declaring more pixels than this, before decoding (default: sized to this "
                 "machine's memory, " + ulr::Fixed(static_cast<double>(ulr::DefaultImagePixelLimit()) / 1e6, 0) + " MP here)");

  ulr::SynthOptions synth;
  InfoArgs info;
  ulr::PreviewOptions preview;
  AddSynthCommand(app, synth);
  AddInfoCommand(app, info);
  AddPreviewCommand(app, preview);
  ulr::RenderOptions render;
  BlendArgs render_blend;
  AddRenderCommand(app, render, render_blend);
  EvalArgs eval;
  AddEvalCommand(app, eval);
  BenchArgs bench;
  AddBenchCommand(app, bench);
  ViewArgs view;
  AddViewCommand(app, view);
  ExportWebArgs export_web;
  AddExportWebCommand(app, export_web);
  ulr::ImportColmapOptions import_colmap;
  AddImportColmapCommand(app, import_colmap);
  ulr::ReconstructOptions reconstruct;
  AddReconstructCommand(app, reconstruct);
  ulr::ImportPszOptions import_psz;
  AddImportPszCommand(app, import_psz);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // 0 for --help, 2 for usage errors
  }
  ulr::Progress::SetQuiet(quiet);

  try {
    if (max_image_megapixels != 0) {
      if (!(max_image_megapixels > 0 && max_image_megapixels <= 1e6)) {
        throw ulr::Error("--max-image-megapixels: must be in (0, 1000000]");
      }
      ulr::SetImagePixelLimit(static_cast<uint64_t>(max_image_megapixels * 1e6));
    }
    if (app.got_subcommand("synth")) {
      const ulr::SynthSummary s = ulr::RunSynth(synth);
      std::cout << "wrote " << s.output.string() << ": " << s.photos << " photos and "
                << s.test_views << " test views at " << s.width << "x" << s.height << " in "
                << s.seconds << " s (" << s.gl_description << ")\n";
    } else if (app.got_subcommand("info")) {
      const ulr::BundleInfo i = ulr::InspectBundle(info.bundle);
      std::cout << (info.json ? ulr::BundleInfoJson(i) + "\n" : ulr::FormatBundleInfo(i));
    } else if (app.got_subcommand("render")) {
      render_blend.Apply(render.blend);
      const ulr::RenderSummary s = ulr::RunRender(render);
      std::cout << "wrote " << s.frames << " frames to " << s.output.string() << ": "
                << s.ms_per_frame << " ms per frame, alpha " << s.alpha << ", textures "
                << s.texture_size << " px (" << s.gpu_mib << " MiB); " << s.gl_description << "\n";
    } else if (app.got_subcommand("bench")) {
      bench.blend.Apply(bench.options.blend);
      const ulr::BenchReport report = ulr::RunBench(bench.options);
      std::cout << ulr::FormatBenchReport(report);
      if ((bench.options.budget_ms > 0 || bench.options.budget_mb > 0) && report.picked < 0) {
        throw ulr::Error("bench: no setting fits --budget-ms / --budget-mb");
      }
    } else if (app.got_subcommand("export-web")) {
      if (export_web.port < 1 || export_web.port > 65535) throw ulr::Error("--port: 1..65535");
      const ulr::WebExportReport report = ulr::RunWebExport(export_web.options);
      std::cout << ulr::FormatWebExportReport(report) << std::flush;
      if (export_web.serve) ulr::ServeFolder(report.output, export_web.port);
    } else if (app.got_subcommand("eval")) {
      eval.blend.Apply(eval.options.blend);
      if (!eval.options.poses.empty()) {
        std::cout << ulr::FormatGeometryComparison(ulr::RunGeometryComparison(eval.options));
        return 0;
      }
      const ulr::EvalReport report = ulr::RunEval(eval.options);
      std::cout << ulr::FormatEvalReport(report);
    } else if (app.got_subcommand("reconstruct")) {
      const ulr::ReconstructSummary s = ulr::RunReconstruct(reconstruct);
      std::cout << "wrote " << s.output.string() << ": COLMAP " << s.colmap_version << " registered "
                << s.registered << " of " << s.photos << " photos";
      if (!s.unregistered.empty()) std::cout << " (left out: " << s.unregistered.front() << ", ...)";
      std::cout << "; proxy: " << s.proxy_route << "\n  camera model " << s.camera_model << "\n  tracks: "
                << s.tracks << "\n  features: "
                << s.features << "\n  matching: " << s.matcher << "\n";
      if (!s.masks.empty()) std::cout << "  masks: " << s.masks << "\n";
      if (!s.surface_choice.empty()) std::cout << "  surface: " << s.surface_choice << "\n";
      std::cout << "  refinement: " << s.refinement << "\n";
      for (const ulr::StageTime& t : s.stages) {
        std::cout << "  " << t.stage << ": " << t.seconds << " s" << (t.reused ? " (reused)" : "") << "\n";
      }
    } else if (app.got_subcommand("import-psz")) {
      const ulr::ImportPszSummary s = ulr::RunImportPsz(import_psz);
      std::cout << "wrote " << s.output.string() << " from a " << s.layout << ": " << s.imported << " of " << s.cameras
                << " cameras (" << s.heldout << " held out; skipped " << s.not_aligned << " not aligned, " << s.disabled
                << " disabled, " << s.missing_photos.size() << " without photos) in " << s.seconds << " s; proxy: "
                << s.proxy_route << "\n";
      for (const std::string& p : s.proxy_passed_over) std::cout << "  not used: " << p << "\n";
      if (!s.surface_choice.empty()) std::cout << "  surface: " << s.surface_choice << "\n";
      if (!s.masks.empty()) std::cout << "  masks: " << s.masks << "\n";
      for (const std::string& n : s.notes) std::cout << "  note: " << n << "\n";
    } else if (app.got_subcommand("import-colmap")) {
      const ulr::ImportSummary s = ulr::RunImportColmap(import_colmap);
      std::cout << "wrote " << s.output.string() << ": " << s.views << " views, " << s.heldout
                << " held out, in " << s.seconds << " s\n";
    } else if (app.got_subcommand("view")) {
      view.blend.Apply(view.options.blend);
      ulr::RunViewer(view.options);
    } else if (app.got_subcommand("preview")) {
      const ulr::PreviewSummary s = ulr::RunPreview(preview);
      std::cout << "wrote " << s.frames << " frames to " << s.output.string() << " ("
                << s.ms_per_frame << " ms per frame; " << s.gl_description << ")\n";
    }
  } catch (const ulr::Interrupted& e) {
    std::cerr << "ulr: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const std::filesystem::filesystem_error& e) {
    // A library's raw text ("filesystem error: cannot ...: [path]") as ulr says it: the
    // file, then what is wrong.
    std::cerr << "ulr: error: " << (e.path1().empty() ? std::string("(no path)") : e.path1().string()) << ": "
              << e.code().message() << (e.path2().empty() ? "" : " (and " + e.path2().string() + ")") << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ulr: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
