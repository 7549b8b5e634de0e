#include "pipeline/colmap/poisson_proxy.h"

#include <cmath>
#include <algorithm>

#include "io/core/error.h"
#include "io/geometry/cell_lattice.h"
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

TriangleMesh KeepFacesInside(const TriangleMesh& mesh, const InsideTest& inside) {
  std::vector<Eigen::Vector3d> centroids;
  centroids.reserve(mesh.faces.size());
  for (const auto& face : mesh.faces) {
    centroids.push_back((mesh.vertices[face[0]] + mesh.vertices[face[1]] + mesh.vertices[face[2]]) / 3.0);
  }
  const std::vector<bool> keep = inside(centroids);
  TriangleMesh out;
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!keep[f]) continue;
    auto kept = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      int& index = remap[static_cast<size_t>(kept[k])];
      if (index < 0) {
        index = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[kept[k]]);
        if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[kept[k]]);
      }
      kept[k] = static_cast<uint32_t>(index);
    }
    out.faces.push_back(kept);
  }
  return out;
}

PoissonProxy MeshWithPoisson(const ColmapInstallation& colmap, const TriangleMesh& cloud, const TriangleMesh& measured,
                             const InsideTest& inside, const fs::path& workspace, const std::string& threads,
                             bool reuse) {
  const fs::path points = workspace / "proxy_points.ply";
  WritePly(points, cloud, PlyFormat::kBinaryFloatPoints);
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
    out.mesh = ReadPly(mesh_file);
    if (inside) out.mesh = KeepFacesInside(out.mesh, inside);
    const Aabb box = BoundingBox(measured);
    const double coverage = PointCoverage(measured, out.mesh, 0.025 * (box.max - box.min).norm());
    out.route = StrCat("poisson_mesher (depth 8, trim ", trim, "; covers ", static_cast<int>(100 * coverage),
                       "% of the points)");
    if (coverage >= 0.9 && !out.mesh.faces.empty()) break;
  }
  if (out.mesh.faces.empty()) throw Error("poisson_mesher produced no surface; pass --mesh");
  return out;
}

}  // namespace ulr
