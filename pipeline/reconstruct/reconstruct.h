// `ulr reconstruct PHOTOS OUT`: photos -> lumigraph bundle through COLMAP's CLI.
//
// Stages (each skipped when its stamp in the workspace says it already ran with the
// same inputs and options; each COLMAP call's log kept there):
//   inputs     before COLMAP runs: every photo decoded, copies left out, grouped by
//              camera (EXIF body, focal length, size; photo_survey.h); every mask, --mesh,
//              the places and the free space checked, all problems at once (input_checks.h)
//   features   feature_extractor per camera group, CPU SIFT (no CUDA needed) on the photo
//              downscaled to the working size, features budgeted by size: feature_budget.h
//   matching   up to 25 photos exhaustive; up to 150 a plan: a first pass (256 features,
//              every pair) gives the view graph, then each photo is matched with its 12
//              strongest partners and 2 capture-order neighbours each side
//              (matching_plan.h); beyond, a vocabulary tree trained on a subsample
//   mapping    mapper (observations beyond 1.5 px dropped); when it registers under
//              95% of the photos, again with relaxed initial-pair settings, keeping
//              the larger model
//   intrinsics the simplest camera model the residuals need (camera_model_selection.h),
//              then the tracks the last adjustment can trust (track_filtering.h): short
//              tracks, narrow rays and observations beyond 2x the RMS dropped, adjusted again
//   proxy      dense stereo with CUDA (dense_stereo.h), else the reliable sparse points
//              (track >= 3, error < 2 px) with normals towards their cameras; with
//              masks: points inside them, gaps filled and the mesh clipped by the
//              visual hull (visual_hull.h); without: points near where the cameras
//              look -> poisson_mesher (depth 8, trim 5; lower while it covers < 90%)
//   bundle     undistortion with exact maps, re-centring, packing (as import-colmap)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/appearance/appearance.h"
#include "pipeline/proxy/proxy_surface.h"
#include "pipeline/reconstruct/workspace_stage.h"

namespace ulr {

struct ReconstructOptions {
  std::filesystem::path photos;     // folder of photos
  std::filesystem::path output;     // bundle directory to create
  std::filesystem::path workspace;  // COLMAP's files and logs; default: OUTPUT.workspace beside it
  // Optional object masks, one per photo, named NAME.png (COLMAP's layout), like the
  // photo, STEM.png/.jpg/... or STEM_mask.* (io/image/mask.h), white = object, read
  // at a 50% threshold: the proxy is built from points inside them, and they go into
  // the bundle for blending and scoring.
  std::filesystem::path masks;
  // Also hide the background from COLMAP's features. Right for a turntable (the room
  // does not turn with the object); wrong for a walk-around, where the room's features
  // are what calibrates the lens.
  bool mask_features = false;
  // Without `masks` (and without `mesh`): estimate the object's masks from the photos
  // (mask_estimate.h: GrabCut seeded by the sparse points where the cameras look) and
  // build the proxy and the bundle's masks from them; false: the sparse points where
  // the cameras look alone, and no masks in the bundle.
  bool estimate_masks = true;
  std::filesystem::path mesh;       // optional: your own proxy mesh in the reconstruction's frame
  // COLMAP camera model; "auto": SIMPLE_RADIAL, then OPENCV and FULL_OPENCV while they
  // lower the reprojection error by 1% with physical parameters (camera_model_selection.h)
  std::string camera_model = "auto";
  // Drop short tracks, narrow rays and outlying observations and adjust again before the
  // proxy (track_filtering.h); false keeps the mapper's tracks as they are.
  bool filter_tracks = true;
  // Pixels of the working size (what SIFT saw): the mapper drops observations beyond it.
  double max_reprojection_error = 1.5;
  // auto: exhaustive up to 25 photos, plan up to 150, else vocab-tree; or one by name:
  // exhaustive (every pair), plan (first pass + neighbours, matching_plan.h), vocab-tree
  // (a tree trained on a subsample of the photos, 30 candidates per photo)
  std::string matcher = "auto";
  // Longest side SfM sees (SIFT on the downscaled photo; poses in full-resolution pixels);
  // 0: 2000 px (feature_budget.h). Photos smaller than this are used as they are.
  int working_size = 0;
  int max_size = 0;                 // longest side of the bundle's undistorted photos (0: keep)
  // Proxy points: auto = dense stereo where COLMAP has CUDA, else sparse; or by name
  std::string proxy = "auto";
  // The surface from sparse points: poisson (poisson_mesher over the points and the hull's
  // fill), visibility (where the rays' free space ends: visibility_cut.h), visibility-poisson,
  // or auto: poisson and visibility both, the bundle keeping the one its own photos prefer
  // (proxy_choice.h; poisson when they cannot tell them apart or nothing can render)
  ProxySurface surface = ProxySurface::kAuto;
  // Photo-consistent refinement of the proxy (photo_refinement.h): its time budget in
  // seconds; 0 = off. Not applied to --mesh. Off by default: on the CI scene it brings
  // the proxy closer to the truth but costs held-out PSNR at the outlines
  // (docs/benchmarks.md, "Masks as evidence").
  double refine_seconds = 0.0;
  bool skip_bad_photos = false;     // leave out photos that do not decode (else an error)
  int holdout_every = 0;            // every Nth photo held out for `ulr eval` (0: none)
  int threads = 0;                  // COLMAP threads; 0: all cores
  bool force = false;               // replace an existing bundle
  AppearanceOptions appearance;     // the photos' gains, fitted once the bundle is made
  void Check() const;
};

struct ReconstructSummary {
  std::filesystem::path output;
  int photos = 0;
  int registered = 0;
  std::vector<std::string> unregistered;  // photo names COLMAP left out
  std::string proxy_route;                // "sparse points + poisson_mesher (trim 5)" or "--mesh"
  std::string surface_choice;             // --surface auto: which surface and why; else empty
  std::string colmap_version;
  std::string camera_model;               // chosen model and why (RMS of each tried)
  std::string tracks;                     // what the track filter dropped before the last adjustment
  std::string matcher;                    // matching route and its size
  std::string features;                   // features per photo and the working size
  std::string masks;                      // which mask naming was found; empty without masks
  std::string refinement;                 // what the photo-consistent refinement did, or "not run"
  std::string appearance;                 // what the appearance stage chose and why
  std::vector<StageTime> stages;
};

ReconstructSummary RunReconstruct(const ReconstructOptions& options);
// What the command prints on stdout: where it wrote and what it did.
std::string FormatReconstructSummary(const ReconstructSummary& s);

}  // namespace ulr
