// Regular lattices of cubic cells over a box, and items bucketed in their cells: the
// visual hull's voxels, and the buckets that let a nearest-item query look at a few
// cells instead of every item (faces for surface distances, vertices for coverage).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/mesh.h"

namespace ulr {

struct CellLattice {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // corner of cell (0, 0, 0)
  double cell_size = 1.0;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();  // cells along x, y, z

  // The cells of `cell_size` from box.min that cover `box`: ceil(extent / cell_size)
  // along each axis, at least one. Throws ulr::Error for a non-positive cell size.
  static CellLattice Covering(const Aabb& box, double cell_size);

  size_t CellCount() const {
    return static_cast<size_t>(size.x()) * static_cast<size_t>(size.y()) * static_cast<size_t>(size.z());
  }
  // x fastest.
  size_t Index(int x, int y, int z) const {
    return (static_cast<size_t>(z) * static_cast<size_t>(size.y()) + static_cast<size_t>(y)) *
               static_cast<size_t>(size.x()) + static_cast<size_t>(x);
  }
  bool Contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < size.x() && y < size.y() && z < size.z();
  }
  // The cell `p` falls in; outside the lattice for points outside the box.
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    return ((p - origin) / cell_size).array().floor().cast<int>().matrix();
  }
  // The nearest cell of the lattice to `p`.
  Eigen::Vector3i ClampedCellOf(const Eigen::Vector3d& p) const {
    return CellOf(p).array().max(0).min(size.array() - 1).matrix();
  }
  Eigen::Vector3d Center(int x, int y, int z) const {
    return origin + cell_size * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
  }
};

// Item indices bucketed in a lattice's cells, stored compactly (counted, then filled
// into one array). Item i goes into every cell from first to last of
// `cells_of(i)` = {first, last} (inclusive; clamped to the lattice by the caller).
class CellBuckets {
 public:
  CellBuckets() = default;
  template <typename CellRangeOf>
  CellBuckets(const CellLattice& lattice, size_t count, const CellRangeOf& cells_of) : lattice_(lattice) {
    start_.assign(lattice_.CellCount() + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<uint32_t> fill;
      if (pass == 1) {
        for (size_t i = 0; i + 1 < start_.size(); ++i) start_[i + 1] += start_[i];
        items_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (size_t item = 0; item < count; ++item) {
        const auto [lo, hi] = cells_of(item);
        for (int z = lo.z(); z <= hi.z(); ++z)
          for (int y = lo.y(); y <= hi.y(); ++y)
            for (int x = lo.x(); x <= hi.x(); ++x) {
              if (pass == 0) ++start_[lattice_.Index(x, y, z) + 1];
              else items_[fill[lattice_.Index(x, y, z)]++] = static_cast<uint32_t>(item);
            }
      }
    }
  }

  const CellLattice& lattice() const { return lattice_; }
  // The items in cell (x, y, z), which must lie in the lattice.
  std::span<const uint32_t> Items(int x, int y, int z) const {
    const size_t i = lattice_.Index(x, y, z);
    return {items_.data() + start_[i], items_.data() + start_[i + 1]};
  }

 private:
  CellLattice lattice_;
  std::vector<uint32_t> start_;  // items of cell i: items_[start_[i] .. start_[i + 1])
  std::vector<uint32_t> items_;
};

// Points bucketed one cell each, for "is any point within `radius` of q" queries: the
// cells are at least `radius` wide, so the 27 cells around q hold every candidate.
// At most `max_cells_along` cells along the longest side keep memory bounded. `points`
// is referenced, not copied: it must outlive the buckets.
class PointBuckets {
 public:
  PointBuckets(const std::vector<Eigen::Vector3d>& points, double radius, int max_cells_along = 256);
  bool AnyWithin(const Eigen::Vector3d& q) const;
  // The point nearest to q within the radius, if any.
  std::optional<uint32_t> NearestWithin(const Eigen::Vector3d& q) const;
  // Every point within the radius of q, in no particular order.
  std::vector<uint32_t> AllWithin(const Eigen::Vector3d& q) const;

 private:
  // Calls visit(i) for the points within the radius of q until it returns false.
  template <typename Visit>
  void VisitWithin(const Eigen::Vector3d& q, const Visit& visit) const;

  const std::vector<Eigen::Vector3d>& points_;
  double radius_;
  CellBuckets buckets_;
};

}  // namespace ulr
