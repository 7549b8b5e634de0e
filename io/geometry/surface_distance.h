// Distances between surfaces: how far a reconstructed proxy lies from a reference mesh.
//
// Distances are to the triangles, not to their vertices: a nearest-vertex measure adds
// about half the vertex spacing and would hide a proxy better than that. The chamfer distance averages over points
// spread evenly by area, so a finely tessellated patch does not outweigh the rest.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/cell_lattice.h"
#include "io/geometry/mesh.h"

namespace ulr {

// The point of triangle (a, b, c) nearest to p (exact; degenerate triangles included).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

// Nearest-triangle queries against one mesh, through a uniform grid of its faces.
class SurfaceDistance {
 public:
  // Throws ulr::Error for a mesh without faces or with bad face indices.
  explicit SurfaceDistance(const TriangleMesh& mesh);
  // Euclidean distance from p to the nearest point of any face.
  double operator()(const Eigen::Vector3d& p) const;

 private:
  std::vector<Eigen::Vector3d> vertices_;  // copies: the query does not depend on the caller's mesh
  std::vector<std::array<uint32_t, 3>> mesh_faces_;
  CellBuckets faces_;  // face indices by cell
};

// `count` points spread over the faces in proportion to their area, from a fixed seed
// (the same mesh always gives the same samples).
std::vector<Eigen::Vector3d> SurfaceSamples(const TriangleMesh& mesh, size_t count, uint64_t seed = 1);

struct ChamferDistance {
  double a_to_b = 0.0;  // mean distance from points spread over A to the surface of B
  double b_to_a = 0.0;
  double a_to_b_p90 = 0.0;  // 90th percentiles: a few far-off patches show here first
  double b_to_a_p90 = 0.0;
  double Symmetric() const { return 0.5 * (a_to_b + b_to_a); }
};

// Symmetric chamfer distance with `samples` points on each mesh.
ChamferDistance MeasureChamfer(const TriangleMesh& a, const TriangleMesh& b, size_t samples = 20000);

}  // namespace ulr
