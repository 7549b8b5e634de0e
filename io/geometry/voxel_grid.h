// An occupancy grid: which cells of a lattice are filled (the visual hull's voxels).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/cell_lattice.h"

namespace ulr {

struct VoxelGrid : CellLattice {
  std::vector<uint8_t> occupied;  // one per cell, CellLattice::Index order

  bool Occupied(int x, int y, int z) const { return Contains(x, y, z) && occupied[Index(x, y, z)]; }
  // Occupied within `dilation` voxels of `p` (a Chebyshev neighbourhood).
  bool Near(const Eigen::Vector3d& p, int dilation) const;
  size_t OccupiedCount() const;
};

}  // namespace ulr
