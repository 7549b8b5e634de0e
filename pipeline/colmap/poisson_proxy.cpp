#include "pipeline/colmap/poisson_proxy.h"

#include <algorithm>
#include <cmath>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/hash.h"
#include "io/geometry/cell_lattice.h"
#include "io/geometry/mesh_topology.h"
#include "io/ply/ply.h"

namespace ulr {
namespace fs = std::filesystem;

// A trimmed Poisson mesh full of holes leaves many points uncovered.
double PointCoverage(const TriangleMesh& cloud, const TriangleMesh& mesh, double tolerance) {
  if (mesh.vertices.empty() || cloud.vertices.empty()) return 0.0;
  const PointBuckets vertices(mesh.vertices, tolerance);
  const auto covered = std::count_if(cloud.vertices.begin(), cloud.vertices.end(),
                                     [&](const Eigen::Vector3d& p) { return vertices.AnyWithin(p); });
  return static_cast<double>(covered) / static_cast<double>(cloud.vertices.size());
}

TriangleMesh OrientTowardsCameras(const std::vector<SeenPoint>& points, size_t min_views) {
  TriangleMesh cloud;
  for (const SeenPoint& point : points) {
    if (point.seen_from.size() < min_views) continue;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& center : point.seen_from) normal += (center - point.xyz).normalized();
    if (normal.norm() < 1e-9) continue;
    cloud.vertices.push_back(point.xyz);
    cloud.normals.push_back(normal.normalized());
    cloud.colors.push_back(point.rgb);
  }
  return cloud;
}

TriangleMesh FaceCentroids(const TriangleMesh& mesh) {
  TriangleMesh centroids;
  centroids.vertices.reserve(mesh.faces.size());
  centroids.normals.reserve(mesh.faces.size());
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices[face[0]], &b = mesh.vertices[face[1]], &c = mesh.vertices[face[2]];
    centroids.vertices.push_back((a + b + c) / 3.0);
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    const double length = normal.norm();
    centroids.normals.push_back(length > 0.0 ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::UnitZ());
  }
  return centroids;
}

TriangleMesh KeepFacesInside(const TriangleMesh& mesh, const InsideTest& inside) {
  return KeepFaces(mesh, inside(FaceCentroids(mesh)));
}

PoissonProxy MeshWithPoisson(const ColmapInstallation& colmap, const TriangleMesh& cloud, const TriangleMesh& measured,
                             const InsideTest& inside, const fs::path& workspace, const std::string& threads,
                             bool reuse) {
  const fs::path points = workspace / "proxy_points.ply";
  WritePly(points, cloud, PlyFormat::kBinaryFloatPoints);
  // Earlier meshes stand only for the same points from the same poisson_mesher: a mask
  // fixed in place (same folder, so the same stage stamp) changes the points, and the
  // surface is meshed again. Otherwise they stand whichever stage asks (--surface auto's
  // and --surface poisson's runs share them): poisson_mesher on two threads does not
  // give the same faces twice.
  const fs::path fingerprint_file = workspace / "proxy_points.fnv1a";
  const std::string fingerprint =
      StrCat(Fnv1a64(ReadWholeFile(points)), " ", colmap.version, colmap.cuda ? " CUDA" : "", "\n");
  if (reuse && (!fs::exists(fingerprint_file) || ReadWholeFile(fingerprint_file) != fingerprint)) reuse = false;
  if (!reuse) {
    // Meshes of other points must not stand for these if this run stops half way.
    fs::remove(fingerprint_file);
    for (const char* trim : {"5", "3", "0"}) fs::remove(workspace / StrCat("proxy_mesh_trim", trim, ".ply"));
  }
  PoissonProxy out;
  // Trimming cuts away surface Poisson guessed far from the points; an inside test does
  // that better, and trimming also cuts where the points are thin, leaving holes that
  // render as nothing (docs/benchmarks.md, dense preset).
  const std::vector<const char*> trims = inside ? std::vector<const char*>{"0"} : std::vector<const char*>{"5", "3", "0"};
  for (const char* trim : trims) {
    const fs::path mesh_file = workspace / StrCat("proxy_mesh_trim", trim, ".ply");
    if (!fs::exists(mesh_file) || !reuse) {
      out.ran = true;
      RunColmap(colmap, "poisson_mesher",
                {"--input_path", points.string(), "--output_path", mesh_file.string(), "--PoissonMeshing.depth", "8",
                 "--PoissonMeshing.trim", trim, "--PoissonMeshing.num_threads", threads},
                workspace / "poisson_mesher.log");
    }
    if (!fs::exists(mesh_file)) {
      // poisson_mesher can fail with exit status 0: its log says why.
      throw Error(StrCat("poisson_mesher wrote no mesh; see ", (workspace / "poisson_mesher.log").string()));
    }
    // poisson_mesher now and then writes a NaN vertex (seen once in the CI-preset test
    // without masks): it and its faces go, and the hole they leave is closed below.
    size_t non_finite = 0;
    out.mesh = ReadPly(mesh_file, {.drop_non_finite = true}, &non_finite);
    if (inside) out.mesh = KeepFacesInside(out.mesh, inside);
    const Aabb box = BoundingBox(measured);
    const double coverage = PointCoverage(measured, out.mesh, 0.025 * (box.max - box.min).norm());
    out.route = StrCat("poisson_mesher (depth 8, trim ", trim, "; covers ", static_cast<int>(100 * coverage),
                       "% of the points", non_finite > 0 ? StrCat("; ", non_finite, " non-finite vertices dropped") : "",
                       ")");
    if (coverage >= 0.9 && !out.mesh.faces.empty()) break;
  }
  if (out.mesh.faces.empty()) throw Error("poisson_mesher produced no surface; pass --mesh");
  WriteFileAtomically(fingerprint_file, fingerprint);
  // Islands (stray points that Poisson closed a surface around, above the object or in
  // the room) would pull the scene frame off the object and ghost in the render; small
  // holes (the clip's bites) render as nothing.
  out.topology = CleanTopology(out.mesh);
  out.route += "; " + out.topology.Describe();
  return out;
}

}  // namespace ulr
