// The simplest camera model that explains the photos. COLMAP estimates SIMPLE_RADIAL
// (one focal length, the principal point fixed at the image centre, one radial term);
// each richer model is tried by bundle adjustment from that solution and kept only
// when it lowers the reprojection error clearly and its parameters stay physical.
// Richer models on weak geometry (an object in the middle of a black frame gives no
// features near the borders) otherwise fit noise and move the principal point by
// tens of pixels, which tilts every camera.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/colmap/colmap_model.h"
#include "pipeline/colmap/colmap_cli.h"

namespace ulr {

// Pixels between where `point` projects in the track element's image and where that
// image saw it; +inf when the point is behind the camera.
double ObservationError(const ColmapModel& model, const ColmapPoint3D& point, const ColmapTrackElement& t);

// Root mean square of all observations' reprojection errors (those in front of their
// cameras), pixels.
double ReprojectionRms(const ColmapModel& model);

// COLMAP's bundle_adjuster on `model` (intrinsics and poses, the principal point when
// asked, 100 iterations at most): written to `in`, adjusted into `out` (both replaced),
// logged to `log`. Returns the adjusted model.
ColmapModel AdjustBundle(const ColmapModel& model, const ColmapInstallation& colmap, const std::filesystem::path& in,
                         const std::filesystem::path& out, const std::filesystem::path& log,
                         bool refine_principal_point);

// The same cameras in the next richer model, with the new terms at zero (so the
// projection is unchanged): SIMPLE_RADIAL -> OPENCV -> FULL_OPENCV. Throws for others.
CameraIntrinsics PromoteIntrinsics(const CameraIntrinsics& camera);

// A principal point within 5% of the image centre, fx/fy within 2% of each other and a
// radial mapping that stays monotonic out to the image corners. `why` says what failed.
bool IntrinsicsArePhysical(const CameraIntrinsics& camera, std::string* why);

struct CameraModelTrial {
  std::string model;  // COLMAP name
  double rms_px = 0.0;
  bool accepted = false;
  std::string note;   // why it was kept or not
};

struct CameraModelChoice {
  std::string model;                    // the model the result uses
  std::vector<CameraModelTrial> trials;  // in the order tried, SIMPLE_RADIAL first
  std::string Reason() const;           // one line for the summary and provenance
};

// Tries richer models on `model` (replaced by the accepted one) with colmap
// bundle_adjuster; work files and logs under `workspace`. A model needs to lower the
// RMS by `min_gain` (0.01: 1%) to be kept.
CameraModelChoice SelectCameraModel(ColmapModel& model, const ColmapInstallation& colmap,
                                    const std::filesystem::path& workspace, double min_gain = 0.01);

}  // namespace ulr
