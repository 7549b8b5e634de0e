// Which measured points a sparse proxy is made from, and the visual-hull samples that
// fill and clip it where masks are given (`ulr reconstruct` without dense stereo).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/colmap/colmap_model.h"
#include "io/geometry/mesh.h"
#include "io/geometry/voxel_grid.h"
#include "pipeline/colmap/poisson_proxy.h"
#include "pipeline/proxy/floor_plane.h"
#include "pipeline/proxy/visual_hull.h"

namespace ulr {

// Sparse points fit to be a surface sample: seen in 3 photos, mean reprojection error
// under `max_error_px` (2 px of the image SIFT saw, in the model's pixels).
std::vector<uint64_t> ReliablePoints(const ColmapModel& model, double max_error_px = 2.0);

// Keeps the points that fall inside the object mask in most of the photos that see
// them (one mask in memory at a time: masks of 300 large photos would not fit).
std::vector<uint64_t> PointsInsideMasks(const ColmapModel& model, const std::vector<uint64_t>& ids,
                                        const std::filesystem::path& masks);

// Without masks, an object capture still says where the object is: the point nearest to
// all optical axes, and within the median camera distance of it (the room, the far wall
// lie beyond). Empty when the axes are close to parallel (a facade, a painting) and the
// point is not defined.
struct LookedAtBall {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};
std::optional<LookedAtBall> WhereCamerasLook(const ColmapModel& model);

// The points of `ids` inside the ball.
std::vector<uint64_t> PointsInBall(const ColmapModel& model, const std::vector<uint64_t>& ids,
                                   const LookedAtBall& ball);

// Drops the cloud's points outside the ball where the cameras look, saying how many
// stayed. Returns false, keeping everything, when there is no such ball.
bool CropToWhereCamerasLook(const ColmapModel& model, TriangleMesh& cloud, std::string* note);

// The chosen points with normals pointing at the cameras that see them.
TriangleMesh OrientedPoints(const ColmapModel& model, const std::vector<uint64_t>& ids);
// The chosen points and the centres of the cameras that see them.
std::vector<SeenPoint> SeenPoints(const ColmapModel& model, const std::vector<uint64_t>& ids);

// With masks: the visual hull fills where the sparse points leave gaps (samples of its
// outline outside the voxels that hold sparse points, and hiding none, join the cloud),
// and sparse points outside the hull (mismatches) leave it. The hull is carved by vote
// (`voting`): one mask that cuts into the object does not cut the proxy. Returns the
// hull, whose voxel size sets the clip's tolerance and whose report names the masks the
// others overruled; `offsets` gets each mask's offset against the others (the clip must
// read the masks through them too). `occluder_ids`: the sparse points not on the object
// (outside the masks), which hide it from photos they stand in front of (HullOcclusion).
// `floor` (may be null): the plane the object stands on; the hull ends there.
VisualHull AddVisualHull(const ColmapModel& model, const std::vector<uint64_t>& point_ids,
                         const std::vector<uint64_t>& occluder_ids, const FloorPlane* floor,
                         const std::filesystem::path& masks, int threads, TriangleMesh& cloud, std::string* note,
                         const HullVoting& voting, MaskOffsets& offsets);

}  // namespace ulr
