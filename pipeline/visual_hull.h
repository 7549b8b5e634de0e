// The visual hull of an object: the space whose every point projects inside the object
// mask of every photo that sees it. It has the true silhouettes but fills concavities
// (a jug's mouth, the bays of a colonnade), so the proxy uses it to fill where the
// sparse points leave gaps and to cut away what lies outside it, never alone.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "io/colmap_model.h"
#include "io/mesh.h"

namespace ulr {

struct VoxelGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // corner of voxel (0, 0, 0)
  double voxel_size = 1.0;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  std::vector<uint8_t> occupied;  // x fastest

  size_t Index(int x, int y, int z) const {
    return (static_cast<size_t>(z) * static_cast<size_t>(size.y()) + static_cast<size_t>(y)) *
               static_cast<size_t>(size.x()) + static_cast<size_t>(x);
  }
  bool Occupied(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < size.x() && y < size.y() && z < size.z() && occupied[Index(x, y, z)];
  }
  Eigen::Vector3d Center(int x, int y, int z) const {
    return origin + voxel_size * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
  }
  // Occupied within `dilation` voxels of `p` (a Chebyshev neighbourhood).
  bool Near(const Eigen::Vector3d& p, int dilation) const;
  size_t OccupiedCount() const;
};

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
// a fraction of a pixel, and the gradient gives its normal. On the CI jug the samples
// on its body are a median 0.2% of the radius from the true surface, voxel centres
// 1.2%. Boundary voxels the masks do not explain (more than 1.5 voxels from every
// outline) give no sample.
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
