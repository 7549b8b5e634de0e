// Tracks the final bundle adjustment can trust. COLMAP's mapper keeps every track of two
// photos and every observation within its tolerance (1.5 px of the working size here,
// 4 px by COLMAP's default); on a capture whose object is shiny (features on highlights
// that slide over the surface) those bias the focal length against the radial distortion: 0.85% long on the synthetic bowl, which cost 1.3 dB of held-out
// PSNR before any proxy was built (docs/benchmarks.md, "Where the gap comes
// from"). Dropping them and adjusting again takes the bias out.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "io/colmap/colmap_model.h"
#include "pipeline/colmap/colmap_cli.h"

namespace ulr {

struct TrackFilter {
  double max_error_rms = 2.0;     // observations off by more than this many times the model's RMS go
  double min_error_px = 0.5;      // ... but never a threshold below this (pixels of the model)
  size_t min_track_length = 3;    // points seen by fewer photos go (two rays fix nothing)
  double min_angle_deg = 2.0;     // points whose rays meet at less than this go (depth unknown)
  // The adjustment after filtering refines the principal point too; false keeps it (where
  // the camera model selection refused to move it: camera_model_selection.h).
  bool refine_principal_point = true;
};

struct TrackFilterReport {
  double threshold_px = 0.0;      // the observation error threshold used
  size_t observations_dropped = 0;
  size_t points_dropped = 0;      // short tracks, narrow angles (their observations not counted above)
  size_t points_kept = 0;
  size_t points_triangulated = 0; // points after triangulating again with the adjusted cameras
  double rms_before_px = 0.0;     // the model's reprojection RMS before filtering and after adjusting
  double rms_after_px = 0.0;
  bool adjusted = false;          // bundle_adjuster ran on the filtered model
  std::string Describe() const;   // one line for the summary
};

// Drops from `model` the observations and points `filter` names (the images' 2D points
// lose their link to a dropped point). Pure: no COLMAP.
TrackFilterReport FilterTracks(ColmapModel& model, const TrackFilter& filter = {});

// What COLMAP's point_triangulator needs to triangulate the matches again.
struct Retriangulation {
  std::filesystem::path database;  // the matches
  std::filesystem::path images;    // the photos (for the points' colours)
  std::vector<std::string> args;   // more options (threads, the mapper's tolerances)
};

// FilterTracks, then COLMAP's bundle_adjuster on the result (intrinsics and poses; the
// principal point as `filter` says), then point_triangulator with those cameras held fixed, so that
// the proxy gets back the points the filter took (a short track still says where the
// surface is); work files and logs under `workspace`. Keeps the model as it was when too
// few points would be left to adjust (under 100, or an image with under 15).
TrackFilterReport TightenTracks(ColmapModel& model, const ColmapInstallation& colmap,
                                const std::filesystem::path& workspace, const Retriangulation& triangulation,
                                const TrackFilter& filter = {});

}  // namespace ulr
