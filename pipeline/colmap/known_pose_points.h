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
#include "io/colmap/colmap_model.h"

namespace ulr {

struct KnownPoseOptions {
  double max_pair_angle_deg = 60.0;  // pairs whose optical axes differ by more cannot share much of the object
  int threads = 1;                   // COLMAP's threads
};

// `views`: undistorted, below `bundle_dir` (their images as a bundle names them), posed
// with cam_from_local as cam_from_world. Work files in `workspace`. The model's images
// are named as the views' image files (so their masks are found beside them).
ColmapModel TriangulateWithKnownPoses(const ColmapInstallation& colmap, const std::vector<BundleView>& views,
                                      const std::filesystem::path& bundle_dir, const std::filesystem::path& workspace,
                                      const KnownPoseOptions& options);

// "580 overlapping pairs matched, 1172 points".
std::string DescribeTriangulation(const ColmapModel& model);

}  // namespace ulr
