#include "io/geometry/cell_lattice.h"

#include <algorithm>
#include <cmath>

#include "io/core/error.h"

namespace ulr {

CellLattice CellLattice::Covering(const Aabb& box, double cell_size) {
  if (!(cell_size > 0) || !std::isfinite(cell_size)) {
    throw Error(StrCat("cell lattice: cell size must be positive and finite (got ", cell_size, ")"));
  }
  CellLattice lattice;
  lattice.origin = box.min;
  lattice.cell_size = cell_size;
  const Eigen::Vector3d extent = box.max - box.min;
  for (int a = 0; a < 3; ++a) lattice.size(a) = std::max(1, static_cast<int>(std::ceil(extent(a) / cell_size)));
  return lattice;
}

namespace {

Aabb BoxOf(const std::vector<Eigen::Vector3d>& points) {
  Aabb box{points.front(), points.front()};
  for (const Eigen::Vector3d& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

CellBuckets BucketPoints(const std::vector<Eigen::Vector3d>& points, double radius, int max_cells_along) {
  if (points.empty()) return {};
  const Aabb box = BoxOf(points);
  const double longest = (box.max - box.min).maxCoeff();
  const CellLattice lattice = CellLattice::Covering(box, std::max({radius, longest / max_cells_along, 1e-300}));
  return CellBuckets(lattice, points.size(), [&](size_t i) {
    const Eigen::Vector3i c = lattice.ClampedCellOf(points[i]);
    return std::pair{c, c};
  });
}

}  // namespace

PointBuckets::PointBuckets(const std::vector<Eigen::Vector3d>& points, double radius, int max_cells_along)
    : points_(points), radius_(radius), buckets_(BucketPoints(points, radius, max_cells_along)) {}

template <typename Visit>
void PointBuckets::VisitWithin(const Eigen::Vector3d& q, const Visit& visit) const {
  if (points_.empty()) return;
  const CellLattice& lattice = buckets_.lattice();
  const Eigen::Vector3i c = lattice.CellOf(q);
  const double radius2 = radius_ * radius_;
  for (int z = c.z() - 1; z <= c.z() + 1; ++z)
    for (int y = c.y() - 1; y <= c.y() + 1; ++y)
      for (int x = c.x() - 1; x <= c.x() + 1; ++x) {
        if (!lattice.Contains(x, y, z)) continue;
        for (const uint32_t i : buckets_.Items(x, y, z)) {
          if ((points_[i] - q).squaredNorm() < radius2 && !visit(i)) return;
        }
      }
}

bool PointBuckets::AnyWithin(const Eigen::Vector3d& q) const {
  bool any = false;
  VisitWithin(q, [&](uint32_t) { return !(any = true); });
  return any;
}

std::optional<uint32_t> PointBuckets::NearestWithin(const Eigen::Vector3d& q) const {
  std::optional<uint32_t> nearest;
  double best = 0.0;
  VisitWithin(q, [&](uint32_t i) {
    const double d = (points_[i] - q).squaredNorm();
    if (!nearest || d < best) nearest = i, best = d;
    return true;
  });
  return nearest;
}

std::vector<uint32_t> PointBuckets::AllWithin(const Eigen::Vector3d& q) const {
  std::vector<uint32_t> within;
  VisitWithin(q, [&](uint32_t i) {
    within.push_back(i);
    return true;
  });
  return within;
}

}  // namespace ulr
