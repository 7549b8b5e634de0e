// A proxy mesh from oriented points through COLMAP's poisson_mesher (depth 8), shared by
// `ulr reconstruct` and `ulr import-psz`. Trim is sensitive: 5 suits a well-sampled
// object, but too high a trim empties or fragments the mesh (holes render as nothing),
// so trims 5, 3, 0 are tried and the first whose mesh covers 90% of the measured
// points is kept.
#pragma once

#include <filesystem>
#include <string>

#include "io/mesh.h"
#include "pipeline/colmap_cli.h"
#include "pipeline/visual_hull.h"

namespace ulr {

struct PoissonProxy {
  TriangleMesh mesh;
  std::string route;  // "poisson_mesher (depth 8, trim 5; covers 96% of the points)"
  bool ran = false;   // false: meshes from an earlier run in `workspace` were reused
};

// `cloud`: the points to mesh, with normals (and colours); `measured`: the points whose
// coverage decides the trim (the cloud without any hull fill). With `hull`, faces outside
// it are cut away. Work files in `workspace`; `reuse` lets earlier meshes stand.
PoissonProxy MeshWithPoisson(const ColmapInstallation& colmap, const TriangleMesh& cloud, const TriangleMesh& measured,
                             const VoxelGrid* hull, const std::filesystem::path& workspace, const std::string& threads,
                             bool reuse);

// Share of `points` with a mesh vertex within `tolerance` (hashed, 27 cells per point).
double PointCoverage(const TriangleMesh& points, const TriangleMesh& mesh, double tolerance);

// The faces whose centroid lies within a voxel of the hull, and the vertices they use.
TriangleMesh ClipToHull(const TriangleMesh& mesh, const VoxelGrid& hull);

}  // namespace ulr
