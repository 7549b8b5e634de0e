// A proxy mesh from oriented points through COLMAP's poisson_mesher (depth 8), shared by
// `ulr reconstruct` and `ulr import-psz`. Trim is sensitive: 5 suits a well-sampled
// object, but too high a trim empties or fragments the mesh (holes render as nothing),
// so trims 5, 3, 0 are tried and the first whose mesh covers 90% of the measured
// points is kept.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "io/geometry/mesh.h"
#include "io/geometry/mesh_topology.h"
#include "pipeline/colmap/colmap_cli.h"

namespace ulr {

// A measured point (a COLMAP sparse point, an Agisoft tie point) and the centres of
// the cameras that saw it.
struct SeenPoint {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> seen_from;
  std::array<uint8_t, 3> rgb = {128, 128, 128};  // PoissonRecon's reader wants colours too
};

// The points seen from at least `min_views` cameras, each with its normal towards the
// cameras that saw it (the mean of the unit vectors to them; a point whose vectors
// cancel is dropped): the oriented samples Poisson meshing needs.
TriangleMesh OrientTowardsCameras(const std::vector<SeenPoint>& points, size_t min_views = 3);

// A flag per face of a mesh, read from its faces' centroids (with the faces' unit
// normals, as FaceCentroids gives them), in order.
using CentroidTest = std::function<std::vector<bool>(const TriangleMesh& centroids)>;
// Which faces lie inside the object.
using InsideTest = CentroidTest;

// The faces' centroids as points, each with its face's unit normal (+z for a face
// without area).
TriangleMesh FaceCentroids(const TriangleMesh& mesh);

// The faces whose centroid `inside` keeps, and the vertices they use.
TriangleMesh KeepFacesInside(const TriangleMesh& mesh, const InsideTest& inside);

struct PoissonProxy {
  TriangleMesh mesh;
  std::string route;  // "poisson_mesher (depth 8, trim 5; covers 96% of the points)"
  bool ran = false;   // false: meshes from an earlier run in `workspace` were reused
  TopologyReport topology;  // islands removed and holes closed after meshing
};

// `cloud`: the points to mesh, with normals (and colours); `measured`: the points whose
// coverage decides the trim (the cloud without any hull fill). Faces whose centroid
// `inside` rejects are cut away, and then nothing is trimmed; an empty test keeps all
// faces and trims 5, then 3, then 0 until the mesh covers 90% of `measured`. Then
// islands are dropped and small holes closed (CleanTopology). Work files
// in `workspace`; `reuse` lets earlier meshes of the same points (and poisson_mesher)
// stand.
PoissonProxy MeshWithPoisson(const ColmapInstallation& colmap, const TriangleMesh& cloud, const TriangleMesh& measured,
                             const InsideTest& inside, const std::filesystem::path& workspace,
                             const std::string& threads, bool reuse);

// Share of `points` with a mesh vertex within `tolerance`.
double PointCoverage(const TriangleMesh& points, const TriangleMesh& mesh, double tolerance);

}  // namespace ulr
