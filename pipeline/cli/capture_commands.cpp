// The commands that make a bundle: synth, reconstruct, import-psz, import-colmap; and
// appearance, which fits an existing one's photo gains.
#include <ostream>

#include "pipeline/appearance/appearance.h"
#include "pipeline/cli/command.h"
#include "pipeline/cli/named_option.h"
#include "pipeline/import/import_colmap.h"
#include "pipeline/import/import_psz.h"
#include "pipeline/reconstruct/reconstruct.h"
#include "pipeline/synth/synth.h"

namespace ulr::cli {
namespace {

// The surface a proxy from sparse points takes (proxy/sparse_proxy.h), for reconstruct
// and import-psz alike.
void AddSurfaceOption(CLI::App* cmd, ProxySurface& surface) {
  AddNamedOption(cmd, "--surface", surface, ParseProxySurface, ProxySurfaceName(surface),
                 "The proxy's surface from sparse points: auto (poisson and visibility both, keeping the one "
                 "that renders every 6th photo better from the others, by at least 0.2 dB; else poisson), "
                 "poisson (poisson_mesher over the points and the "
                 "visual hull's fill), visibility (where the free space the photos' rays prove ends: the points' "
                 "Delaunay tetrahedra cut by their rays, within the hull; for thin shells and polished surfaces "
                 "with few points) or visibility-poisson (Poisson, with that cut's surface where neither points "
                 "nor hull say anything)");
}

// The photos' gains (appearance/appearance.h), for every command that makes or fits a bundle.
void AddAppearanceOptions(CLI::App* cmd, AppearanceOptions& appearance) {
  AddNamedOption(cmd, "--appearance", appearance.choice, ParseAppearanceChoice, AppearanceChoiceName(appearance.choice),
                 "A gain per photo so that the photos agree in colour where they see the same surface: none (the "
                 "photos as taken), exposure (one gain per photo), white-balance (one per photo and channel) or "
                 "auto (fits both, renders every 6th photo from the others under none, exposure and white balance, "
                 "and keeps the simplest within --appearance-tolerance of the best appearance-matched PSNR)")
      ->type_name("MODEL");
  cmd->add_option("--appearance-tolerance", appearance.tolerance_db,
                  "auto: dB of the best a simpler appearance model may lose")
      ->capture_default_str();
}

void AddSynth(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<SynthOptions>(
      app, commands, "synth",
      "Synthesize a captured scene with exact ground truth: photos, cameras, mesh, "
      "the ground-truth lumigraph bundle and held-out test views.",
      [](const SynthOptions& o, std::ostream& out) { out << FormatSynthSummary(RunSynth(o)); });
  SynthOptions& o = *options;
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
  cmd->add_option("--white-balance-jitter", o.white_balance_jitter,
                  "Per-photo white balance: each channel's gain exp(N(0, SIGMA)) (0: none)")
      ->capture_default_str();
  cmd->add_option("--vignetting", o.vignetting,
                  "The lens's fall-off, the same in every photo: radiance times 1 + K (r / R)^2, r from the "
                  "image's centre, R half its diagonal (-0.3: corners at 70%; 0: none)")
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

void AddReconstruct(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<ReconstructOptions>(
      app, commands, "reconstruct",
      "Photos -> lumigraph bundle through COLMAP (CPU: SIFT on a working-size copy, planned "
      "matching, mapper, a Poisson proxy from the sparse points), every input checked first, "
      "resumable in a workspace.",
      [](const ReconstructOptions& o, std::ostream& out) { out << FormatReconstructSummary(RunReconstruct(o)); });
  ReconstructOptions& o = *options;
  AddAppearanceOptions(cmd, o.appearance);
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

void AddImportPsz(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<ImportPszOptions>(
      app, commands, "import-psz",
      "Make a lumigraph bundle from an Agisoft PhotoScan/Metashape project (.psz, .psx, or a "
      "cameras.xml export): photos undistorted with Agisoft's exact lens model, poses in the chunk's "
      "frame, masks from its masks.zip. The proxy, in this order: --mesh, the project's own model "
      "(model.zip, the active one, simplified to --max-faces), its tie points, else points triangulated "
      "from the photos with the imported cameras held fixed (COLMAP); points are meshed as reconstruct "
      "meshes them (with masks: inside them, the visual hull, the floor), by Poisson; the summary says "
      "which was used and why not the others.",
      [](const ImportPszOptions& o, std::ostream& out) { out << FormatImportPszSummary(RunImportPsz(o)); });
  ImportPszOptions& o = *options;
  AddAppearanceOptions(cmd, o.appearance);
  cmd->add_option("project", o.project, "The .psz, .psx or cameras .xml")->required();
  cmd->add_option("output", o.output, "Bundle directory to create (must not exist, unless --force)")->required();
  cmd->add_option("--chunk", o.chunk, "Chunk id (-1, the default: the active chunk)");
  cmd->add_option("--photos", o.photos, "Also look for photos by file name in this folder");
  AddSurfaceOption(cmd, o.surface);
  AddNamedOption(cmd, "--estimate-masks", o.estimate_masks, ParseMaskEstimation, MaskEstimationName(o.estimate_masks),
                 "Without masks in the project and with a proxy from points: estimate object masks from the "
                 "photos (GrabCut seeded by the points where the cameras look, as reconstruct does) for the "
                 "visual hull and the bundle. auto: for triangulated points only (the project's tie points "
                 "make a proxy alone, and a scene that fills its photos loses by estimated masks); always; never");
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

void AddImportColmap(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<ImportColmapOptions>(
      app, commands, "import-colmap",
      "Make a lumigraph bundle from a COLMAP sparse model, its photos and a proxy "
      "mesh: photos undistorted to pinhole with exact maps, everything re-centred.",
      [](const ImportColmapOptions& o, std::ostream& out) { out << FormatImportSummary(RunImportColmap(o)); });
  ImportColmapOptions& o = *options;
  AddAppearanceOptions(cmd, o.appearance);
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

void AddAppearance(CLI::App& app, Commands& commands) {
  const auto [cmd, options] = AddCommand<AppearanceCommandOptions>(
      app, commands, "appearance",
      "Fit a gain per photo (exposure, or white balance per channel) so that the photos agree in colour "
      "where they see the same surface, and rewrite the bundle's bundle.json with them (the photos are "
      "never touched; the renderer and the web page apply the gains in linear light).",
      [](const AppearanceCommandOptions& o, std::ostream& out) { out << FormatAppearanceSummary(RunAppearance(o)); });
  AppearanceCommandOptions& o = *options;
  cmd->add_option("bundle", o.bundle, "Bundle directory (its bundle.json is rewritten)")->required();
  AddAppearanceOptions(cmd, o.appearance);
  cmd->add_flag("--dry-run", o.dry_run, "Fit and report; write nothing");
}

}  // namespace

void AddCaptureCommands(CLI::App& app, Commands& commands) {
  AddSynth(app, commands);
  AddReconstruct(app, commands);
  AddImportPsz(app, commands);
  AddImportColmap(app, commands);
  AddAppearance(app, commands);
}

}  // namespace ulr::cli
