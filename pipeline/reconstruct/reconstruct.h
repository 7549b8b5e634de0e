// `ulr reconstruct PHOTOS OUT`: photos -> lumigraph bundle through COLMAP's CLI.
//
// Stages (each skipped when its stamp in the workspace says it already ran with the
// same inputs and options; each COLMAP call's log kept there):
//   photos     every photo decoded, copies left out, grouped by camera (EXIF body,
//              focal length, size): photo_survey.h
//   features   feature_extractor per camera group, CPU SIFT (no CUDA needed)
//   matching   exhaustive (guided) up to 120 photos, else a vocabulary tree built
//              from the photos themselves
//   mapping    mapper (observations beyond 1.5 px dropped); when it registers under
//              95% of the photos, again with relaxed initial-pair settings, keeping
//              the larger model
//   intrinsics the simplest camera model the residuals need (camera_model_selection.h)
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

#include "pipeline/reconstruct/workspace_stage.h"

namespace ulr {

struct ReconstructOptions {
  std::filesystem::path photos;     // folder of photos
  std::filesystem::path output;     // bundle directory to create
  std::filesystem::path workspace;  // COLMAP's files and logs; default: OUTPUT.workspace beside it
  // Optional object masks, NAME.png (COLMAP's mask_path layout): the proxy is built from
  // points inside them, and they go into the bundle for blending and scoring.
  std::filesystem::path masks;
  // Also hide the background from COLMAP's features. Right for a turntable (the room
  // does not turn with the object); wrong for a walk-around, where the room's features
  // are what calibrates the lens.
  bool mask_features = false;
  std::filesystem::path mesh;       // optional: your own proxy mesh in the reconstruction's frame
  // COLMAP camera model; "auto": SIMPLE_RADIAL, then OPENCV and FULL_OPENCV while they
  // lower the reprojection error by 1% with physical parameters (camera_model_selection.h)
  std::string camera_model = "auto";
  double max_reprojection_error = 1.5;  // px: mapper drops observations beyond this
  // auto: exhaustive up to 120 photos, else vocab-tree (a tree built from the photos,
  // 30 candidates per photo); or either one by name
  std::string matcher = "auto";
  // Proxy points: auto = dense stereo where COLMAP has CUDA, else sparse; or by name
  std::string proxy = "auto";
  bool skip_bad_photos = false;     // leave out photos that do not decode (else an error)
  int holdout_every = 0;            // every Nth photo held out for `ulr eval` (0: none)
  int threads = 0;                  // COLMAP threads; 0: all cores
  bool force = false;               // replace an existing bundle
  void Check() const;
};

struct ReconstructSummary {
  std::filesystem::path output;
  int photos = 0;
  int registered = 0;
  std::vector<std::string> unregistered;  // photo names COLMAP left out
  std::string proxy_route;                // "sparse points + poisson_mesher (trim 5)" or "--mesh"
  std::string colmap_version;
  std::string camera_model;               // chosen model and why (RMS of each tried)
  std::string matcher;                    // matching route and its size
  std::vector<StageTime> stages;
};

ReconstructSummary RunReconstruct(const ReconstructOptions& options);

}  // namespace ulr
