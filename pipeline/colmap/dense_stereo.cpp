#include "pipeline/colmap/dense_stereo.h"

#include "io/core/error.h"
#include "io/ply/ply.h"

namespace ulr {
namespace fs = std::filesystem;

TriangleMesh DenseStereoPoints(const ColmapInstallation& colmap, const fs::path& model, const fs::path& photos,
                               const fs::path& workspace, int max_image_size) {
  if (!colmap.cuda) {
    throw Error(StrCat(colmap.executable.string(), " (COLMAP ", colmap.version,
                       ") was built without CUDA: no dense stereo; use the sparse proxy"));
  }
  const fs::path dense = workspace / "dense";
  const fs::path fused = dense / "fused.ply";
  fs::create_directories(dense);
  RunColmap(colmap, "image_undistorter",
            {"--image_path", photos.string(), "--input_path", model.string(), "--output_path", dense.string(),
             "--output_type", "COLMAP", "--max_image_size", std::to_string(max_image_size)},
            workspace / "image_undistorter.log");
  RunColmap(colmap, "patch_match_stereo",
            {"--workspace_path", dense.string(), "--workspace_format", "COLMAP",
             "--PatchMatchStereo.geom_consistency", "1"},
            workspace / "patch_match_stereo.log");
  RunColmap(colmap, "stereo_fusion",
            {"--workspace_path", dense.string(), "--workspace_format", "COLMAP", "--input_type", "geometric",
             "--output_path", fused.string()},
            workspace / "stereo_fusion.log");
  if (!fs::exists(fused)) ThrowIn(fused, "stereo_fusion wrote no point cloud; see stereo_fusion.log beside it");
  TriangleMesh points = ReadPly(fused);
  if (points.vertices.empty()) ThrowIn(fused, "stereo_fusion fused no points");
  if (points.normals.size() != points.vertices.size()) ThrowIn(fused, "fused points carry no normals");
  return points;
}

}  // namespace ulr
