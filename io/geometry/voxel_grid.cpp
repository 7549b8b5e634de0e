#include "io/geometry/voxel_grid.h"

#include <algorithm>

namespace ulr {

bool VoxelGrid::Near(const Eigen::Vector3d& p, int dilation) const {
  const Eigen::Vector3i c = CellOf(p);
  for (int z = c.z() - dilation; z <= c.z() + dilation; ++z)
    for (int y = c.y() - dilation; y <= c.y() + dilation; ++y)
      for (int x = c.x() - dilation; x <= c.x() + dilation; ++x)
        if (Occupied(x, y, z)) return true;
  return false;
}

size_t VoxelGrid::OccupiedCount() const { return static_cast<size_t>(std::count(occupied.begin(), occupied.end(), 1)); }

}  // namespace ulr
