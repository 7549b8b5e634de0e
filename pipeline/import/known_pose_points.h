// Points for a proxy where a project brings cameras but no geometry (a cameras.xml, a
// project copied without its point cloud): triangulated from the undistorted photos with
// the imported cameras held fixed. COLMAP's feature_extractor (each view's own pinhole
// camera, so nothing is estimated), matches_importer on the pairs whose cameras can
// overlap (optical axes within max_pair_angle_deg), then point_triangulator on a model
// written from the imported poses.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/bundle/bundle.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/colmap/poisson_proxy.h"

namespace ulr {

struct KnownPoseOptions {
  double max_pair_angle_deg = 60.0;  // pairs whose optical axes differ by more cannot share much of the object
  double max_error_px = 2.0;         // points reprojecting farther (in any view that sees them) are left out
  int min_views = 3;                 // points seen by fewer views are left out
  std::string threads = "1";         // COLMAP's threads
};

struct KnownPosePoints {
  std::vector<SeenPoint> points;  // world frame (the views' cam_from_local frame)
  size_t pairs = 0;               // pairs matched
  size_t triangulated = 0;        // points COLMAP triangulated, before the filters
  size_t outside_masks = 0;       // of those kept by the filters, outside most views' masks
  std::string Describe() const;
};

// `views`: undistorted, below `bundle_dir` (their images and masks as a bundle names
// them), posed with cam_from_local as cam_from_world. Work files in `workspace`.
KnownPosePoints TriangulateWithKnownPoses(const ColmapInstallation& colmap, const std::vector<BundleView>& views,
                                          const std::filesystem::path& bundle_dir,
                                          const std::filesystem::path& workspace, const KnownPoseOptions& options);

}  // namespace ulr
