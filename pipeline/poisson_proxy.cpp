#include "pipeline/poisson_proxy.h"

#include <cmath>
#include <unordered_map>

#include "io/error.h"
#include "io/ply.h"

namespace ulr {
namespace fs = std::filesystem;

// A trimmed Poisson mesh full of holes leaves many points uncovered. Vertices are hashed
// into cells of the tolerance's size, so each point looks at 27 cells, not every vertex.
double PointCoverage(const TriangleMesh& cloud, const TriangleMesh& mesh, double tolerance) {
  if (mesh.vertices.empty() || cloud.vertices.empty()) return 0.0;
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / tolerance)), static_cast<int>(std::floor(p.y() / tolerance)),
                           static_cast<int>(std::floor(p.z() / tolerance)));
  };
  const auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(c.x()) & 0x1fffff) << 42) |
           (static_cast<uint64_t>(static_cast<uint32_t>(c.y()) & 0x1fffff) << 21) |
           static_cast<uint64_t>(static_cast<uint32_t>(c.z()) & 0x1fffff);
  };
  std::unordered_map<uint64_t, std::vector<Eigen::Vector3d>> cells;
  for (const Eigen::Vector3d& v : mesh.vertices) cells[key(cell_of(v))].push_back(v);
  size_t covered = 0;
  const double tolerance2 = tolerance * tolerance;
  for (const Eigen::Vector3d& p : cloud.vertices) {
    const Eigen::Vector3i c = cell_of(p);
    bool found = false;
    for (int dz = -1; dz <= 1 && !found; ++dz)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dx = -1; dx <= 1 && !found; ++dx) {
          const auto cell = cells.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (cell == cells.end()) continue;
          for (const Eigen::Vector3d& v : cell->second) {
            if ((v - p).squaredNorm() < tolerance2) {
              found = true;
              break;
            }
          }
        }
    covered += found;
  }
  return static_cast<double>(covered) / static_cast<double>(cloud.vertices.size());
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
  // that better, and trimming also cuts where the points are thin: on 297 photos' sparse
  // points, trim 5 left holes in the jug (held-out views 19.0 dB; untrimmed 21.6 dB).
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
