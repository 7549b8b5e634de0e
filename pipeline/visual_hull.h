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
// their empty neighbours: samples of the hull surface for Poisson meshing.
TriangleMesh HullSurfaceSamples(const VoxelGrid& grid);

}  // namespace ulr
