// COLMAP's dense route, for builds with CUDA: image_undistorter -> patch_match_stereo
// (geometric consistency) -> stereo_fusion. Gives a dense, oriented point cloud for the
// proxy; Debian's COLMAP (no CUDA) cannot run it, and `ulr reconstruct` then uses the
// sparse points instead.
#pragma once

#include <filesystem>
#include <string>

#include "io/geometry/mesh.h"
#include "pipeline/colmap/colmap_cli.h"

namespace ulr {

// `model`: a sparse model directory of `photos`; the work goes to `workspace`/dense
// (reused by COLMAP's own checks when it exists). Images are undistorted at up to
// `max_image_size` px. Returns the fused points with normals and colours; throws
// ulr::Error when COLMAP has no CUDA or fusion yields nothing.
TriangleMesh DenseStereoPoints(const ColmapInstallation& colmap, const std::filesystem::path& model,
                               const std::filesystem::path& photos, const std::filesystem::path& workspace,
                               int max_image_size);

}  // namespace ulr
