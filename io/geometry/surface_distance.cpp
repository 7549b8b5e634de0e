#include "io/geometry/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>

#include "io/core/error.h"

namespace ulr {

using Eigen::Vector3d;
using Eigen::Vector3i;

Vector3d ClosestPointOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  // Which Voronoi region of the triangle p falls in, from the signs of dot products
  // (vertex regions first, then edges, else the face); no division by a zero area.
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate (collinear) triangle that slipped past the edge tests
    const Vector3d candidates[3] = {a, b, c};
    Vector3d best = a;
    for (const Vector3d& q : candidates)
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

namespace {

// About two cells per face row along the longest side: a few faces per occupied cell.
// Each face goes into every cell its bounding box meets.
CellBuckets BucketFaces(const TriangleMesh& mesh) {
  const Aabb box = BoundingBox(mesh);
  const Vector3d extent = (box.max - box.min).cwiseMax(1e-12);
  const double cells_along = std::clamp(2.0 * std::cbrt(static_cast<double>(mesh.faces.size())), 1.0, 256.0);
  const CellLattice lattice = CellLattice::Covering({box.min, box.min + extent}, extent.maxCoeff() / cells_along);
  return CellBuckets(lattice, mesh.faces.size(), [&](size_t f) {
    const Vector3d& a = mesh.vertices[mesh.faces[f][0]];
    const Vector3d& b = mesh.vertices[mesh.faces[f][1]];
    const Vector3d& c = mesh.vertices[mesh.faces[f][2]];
    return std::pair{lattice.ClampedCellOf(a.cwiseMin(b).cwiseMin(c)), lattice.ClampedCellOf(a.cwiseMax(b).cwiseMax(c))};
  });
}

const TriangleMesh& CheckedForDistances(const TriangleMesh& mesh) {
  if (mesh.faces.empty()) throw Error("surface distance: the mesh has no faces");
  internal::CheckFaceIndices(mesh, "surface distance");
  return mesh;
}

}  // namespace

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh)
    : vertices_(CheckedForDistances(mesh).vertices), mesh_faces_(mesh.faces), faces_(BucketFaces(mesh)) {}

double SurfaceDistance::operator()(const Vector3d& p) const {
  if (!p.allFinite()) throw Error("surface distance: query point is not finite");
  const CellLattice& lattice = faces_.lattice();
  const Vector3i c = lattice.ClampedCellOf(p);
  double best = INFINITY;
  const int max_ring = lattice.size.maxCoeff();
  for (int k = 0; k <= max_ring; ++k) {
    // Every cell k rings out is at least (k - 1) cells from p along some axis.
    if (k >= 1 && (k - 1) * lattice.cell_size >= best) break;
    const Vector3i lo = (c.array() - k).max(0).matrix(), hi = (c.array() + k).min(lattice.size.array() - 1).matrix();
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const int ring = std::max({std::abs(x - c.x()), std::abs(y - c.y()), std::abs(z - c.z())});
          if (ring != k) continue;
          for (const uint32_t f : faces_.Items(x, y, z)) {
            const auto& face = mesh_faces_[f];
            const Vector3d q = ClosestPointOnTriangle(p, vertices_[face[0]], vertices_[face[1]],
                                                      vertices_[face[2]]);
            best = std::min(best, (q - p).norm());
          }
        }
  }
  return best;
}

std::vector<Vector3d> SurfaceSamples(const TriangleMesh& mesh, size_t count, uint64_t seed) {
  if (mesh.faces.empty()) throw Error("surface samples: the mesh has no faces");
  internal::CheckFaceIndices(mesh, "surface samples");
  std::vector<double> cumulative_area(mesh.faces.size());
  double total = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    const Vector3d& a = mesh.vertices[face[0]];
    total += 0.5 * (mesh.vertices[face[1]] - a).cross(mesh.vertices[face[2]] - a).norm();
    cumulative_area[f] = total;
  }
  if (!(total > 0)) throw Error("surface samples: the mesh has no area");
  // Our own uniform draw from the 64-bit engine, so every standard library gives the
  // same samples (std::uniform_real_distribution's algorithm is unspecified).
  std::mt19937_64 engine(seed);
  const auto uniform = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<Vector3d> samples;
  samples.reserve(count);
  for (size_t s = 0; s < count; ++s) {
    const double at = uniform() * total;
    const size_t f = std::min(mesh.faces.size() - 1, static_cast<size_t>(std::upper_bound(cumulative_area.begin(),
                                                                                           cumulative_area.end(), at) -
                                                                          cumulative_area.begin()));
    // Uniform over the triangle: the square-root warp of the unit square.
    const double r1 = std::sqrt(uniform()), r2 = uniform();
    const auto& face = mesh.faces[f];
    samples.push_back((1 - r1) * mesh.vertices[face[0]] + r1 * (1 - r2) * mesh.vertices[face[1]] +
                      r1 * r2 * mesh.vertices[face[2]]);
  }
  return samples;
}

namespace {

// Mean and 90th percentile of the distances from `points` to `surface`.
std::pair<double, double> DistanceStatistics(const std::vector<Vector3d>& points, const SurfaceDistance& surface) {
  std::vector<double> d;
  d.reserve(points.size());
  double sum = 0;
  for (const Vector3d& p : points) {
    d.push_back(surface(p));
    sum += d.back();
  }
  const auto p90 = d.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(d.size() - 1));
  std::nth_element(d.begin(), p90, d.end());
  return {sum / static_cast<double>(d.size()), *p90};
}

}  // namespace

ChamferDistance MeasureChamfer(const TriangleMesh& a, const TriangleMesh& b, size_t samples) {
  if (samples == 0) throw Error("chamfer distance: needs at least one sample");
  ChamferDistance result;
  std::tie(result.a_to_b, result.a_to_b_p90) = DistanceStatistics(SurfaceSamples(a, samples, 1), SurfaceDistance(b));
  std::tie(result.b_to_a, result.b_to_a_p90) = DistanceStatistics(SurfaceSamples(b, samples, 2), SurfaceDistance(a));
  return result;
}

}  // namespace ulr
