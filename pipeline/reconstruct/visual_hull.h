// The visual hull of an object: the space whose every point projects inside the object
// mask of every photo that sees it. It has the true silhouettes but fills concavities
// (a jug's mouth, the bays of a colonnade), so the proxy uses it to fill where the
// sparse points leave gaps and to cut away what lies outside it, never alone.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "io/colmap/colmap_model.h"
#include "io/geometry/mesh.h"
#include "io/geometry/voxel_grid.h"

namespace ulr {

// Carves `box` at `resolution` voxels along its longest side with the masks of the
// model's images (MASKS/NAME.png, COLMAP's layout; pixels > 0.5 are object), projecting
// through each image's full camera model. A voxel is kept when it falls inside the mask
// of every photo whose frame it falls in, and at least 3 photos see it. One mask is in
// memory at a time. Throws ulr::Error naming a missing mask.
VoxelGrid CarveVisualHull(const ColmapModel& model, const std::filesystem::path& masks, const Aabb& box,
                          int resolution, int threads);

// Centres of the occupied voxels on the hull's boundary, with outward normals from
// their empty neighbours: the hull surface to within a voxel, normals in 26 directions.
TriangleMesh HullSurfaceSamples(const VoxelGrid& grid);

// The hull's signed distance at each point, world units, positive inside: the least,
// over the photos whose frame the point falls in, of its projection's distance to the
// mask outline (pixels, interpolated between pixel centres) times depth over focal
// length. +infinity where no photo sees the point. One mask in memory at a time.
std::vector<double> SilhouetteDistance(const std::vector<Eigen::Vector3d>& points, const ColmapModel& model,
                                       const std::filesystem::path& masks, int threads);

// The boundary samples moved onto the silhouette cones, for Poisson meshing: one Newton
// step along the gradient of SilhouetteDistance puts each voxel centre on the surface to
// a fraction of a pixel, and the gradient gives its normal (voxel centres alone lie up to
// half a voxel off). Boundary voxels the masks do not explain (more than 1.5 voxels from
// every outline) give no sample.
TriangleMesh SilhouetteSurfaceSamples(const VoxelGrid& grid, const ColmapModel& model,
                                      const std::filesystem::path& masks, int threads);

// The samples that hide no measured point. A sample is dropped when, in two or more
// photos, a point of `point_ids` that the photo observes projects near the sample
// (within half the spacing of the points that photo sees, 2-20 px) and lies more than
// `margin` (world units) behind it: the camera saw past it, so the hull there is free
// space silhouettes cannot carve, such as the lid a hull puts over a jug's mouth when
// points inside the mouth are seen. Two photos, so that one stray match drops nothing.
TriangleMesh SamplesNotHidingPoints(const TriangleMesh& samples, const ColmapModel& model,
                                    const std::vector<uint64_t>& point_ids, double margin);

}  // namespace ulr
