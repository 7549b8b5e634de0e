#include "io/geometry/mesh_topology.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>

#include "io/core/format.h"

namespace ulr {

namespace {

double FaceArea(const TriangleMesh& mesh, const std::array<uint32_t, 3>& f) {
  return 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
}

// Union-find over vertices, with path halving.
struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t Find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Join(uint32_t a, uint32_t b) { parent[Find(a)] = Find(b); }
};

// Closes one loop with a fan around its centroid: faces (b, a, centre) for each loop
// edge a -> b, so they turn the same way as the faces that own the loop's edges.
void FillLoop(TriangleMesh& mesh, const std::vector<uint32_t>& loop) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const uint32_t v : loop) centre += mesh.vertices[v];
  centre /= static_cast<double>(loop.size());
  const auto c = static_cast<uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back(centre);
  if (!mesh.normals.empty()) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (const uint32_t v : loop) n += mesh.normals[v];
    mesh.normals.push_back(n.norm() > 0 ? n.normalized() : Eigen::Vector3d::UnitZ());
  }
  if (!mesh.colors.empty()) mesh.colors.push_back(mesh.colors[loop.front()]);
  for (size_t i = 0; i < loop.size(); ++i) mesh.faces.push_back({loop[(i + 1) % loop.size()], loop[i], c});
}

}  // namespace

TriangleMesh KeepFaces(const TriangleMesh& mesh, const std::vector<bool>& keep) {
  internal::CheckFaceIndices(mesh, "KeepFaces");
  TriangleMesh out;
  std::vector<int64_t> remap(mesh.vertices.size(), -1);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!keep[f]) continue;
    std::array<uint32_t, 3> kept = mesh.faces[f];
    for (uint32_t& v : kept) {
      int64_t& index = remap[v];
      if (index < 0) {
        index = static_cast<int64_t>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[v]);
        if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[v]);
        if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[v]);
      }
      v = static_cast<uint32_t>(index);
    }
    out.faces.push_back(kept);
  }
  return out;
}

FaceComponents ConnectedComponents(const TriangleMesh& mesh) {
  internal::CheckFaceIndices(mesh, "ConnectedComponents");
  DisjointSets sets(mesh.vertices.size());
  for (const auto& f : mesh.faces) {
    sets.Join(f[0], f[1]);
    sets.Join(f[1], f[2]);
  }
  std::map<uint32_t, size_t> root_to_component;
  std::vector<double> area;
  std::vector<size_t> faces;
  std::vector<size_t> raw(mesh.faces.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto [it, added] = root_to_component.try_emplace(sets.Find(mesh.faces[i][0]), area.size());
    if (added) {
      area.push_back(0);
      faces.push_back(0);
    }
    raw[i] = it->second;
    area[it->second] += FaceArea(mesh, mesh.faces[i]);
    ++faces[it->second];
  }
  // Relabel so the largest component comes first.
  std::vector<size_t> order(area.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return area[a] > area[b]; });
  std::vector<uint32_t> rank(area.size());
  FaceComponents out;
  for (size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = static_cast<uint32_t>(r);
    out.area.push_back(area[order[r]]);
    out.faces.push_back(faces[order[r]]);
  }
  out.label.resize(mesh.faces.size());
  for (size_t i = 0; i < raw.size(); ++i) out.label[i] = rank[raw[i]];
  return out;
}

std::vector<std::vector<uint32_t>> BoundaryLoops(const TriangleMesh& mesh) {
  internal::CheckFaceIndices(mesh, "BoundaryLoops");
  // Directed edges a -> b of the faces; a boundary edge has no b -> a.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
  std::map<uint32_t, std::vector<uint32_t>> next;  // unused boundary successors of each vertex
  for (const auto& [edge, count] : edges) {
    if (count == 1 && !edges.contains({edge.second, edge.first})) next[edge.first].push_back(edge.second);
  }
  // Walk the boundary edges, each once. Where a walk comes back to a vertex it already
  // holds (a pinch, where two holes touch at one vertex), the part since then is a
  // simple loop of its own: cut it out and walk on.
  std::vector<std::vector<uint32_t>> loops;
  for (auto& [start, successors] : next) {
    while (!successors.empty()) {
      std::vector<uint32_t> path{start};
      std::map<uint32_t, size_t> position{{start, 0}};
      uint32_t v = start;
      while (true) {
        auto it = next.find(v);
        if (it == next.end() || it->second.empty()) break;  // an open chain: not a loop
        const uint32_t w = it->second.back();
        it->second.pop_back();
        const auto seen = position.find(w);
        if (seen == position.end()) {
          position[w] = path.size();
          path.push_back(w);
          v = w;
          continue;
        }
        std::vector<uint32_t> loop(path.begin() + static_cast<std::ptrdiff_t>(seen->second), path.end());
        for (const uint32_t u : loop) position.erase(u);
        path.resize(seen->second);
        if (loop.size() >= 3) loops.push_back(std::move(loop));
        if (path.empty()) break;
        position[w] = path.size();
        path.push_back(w);
        v = w;
      }
    }
  }
  return loops;
}

std::vector<bool> FacesReachedFromBoundary(const TriangleMesh& mesh, const std::vector<bool>& through) {
  internal::CheckFaceIndices(mesh, "FacesReachedFromBoundary");
  std::vector<std::vector<uint32_t>> faces_of(mesh.vertices.size());
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    for (const uint32_t v : mesh.faces[f]) faces_of[v].push_back(f);
  }
  std::vector<bool> reached(mesh.faces.size(), false);
  std::vector<uint32_t> frontier;
  for (const auto& loop : BoundaryLoops(mesh)) {
    for (const uint32_t v : loop) {
      for (const uint32_t f : faces_of[v]) {
        if (through[f] && !reached[f]) reached[f] = true, frontier.push_back(f);
      }
    }
  }
  while (!frontier.empty()) {
    const uint32_t f = frontier.back();
    frontier.pop_back();
    for (const uint32_t v : mesh.faces[f]) {
      for (const uint32_t g : faces_of[v]) {
        if (through[g] && !reached[g]) reached[g] = true, frontier.push_back(g);
      }
    }
  }
  return reached;
}

TopologyReport CleanTopology(TriangleMesh& mesh, const TopologyCleanup& cleanup) {
  TopologyReport report;
  if (mesh.faces.empty()) return report;
  const FaceComponents components = ConnectedComponents(mesh);
  const double total = std::accumulate(components.area.begin(), components.area.end(), 0.0);
  std::vector<bool> keep(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const uint32_t c = components.label[f];
    keep[f] = c == 0 || components.area[c] >= cleanup.min_component_share * components.area[0];
  }
  for (size_t c = 1; c < components.area.size(); ++c) {
    if (components.area[c] >= cleanup.min_component_share * components.area[0]) continue;
    ++report.components_removed;
    report.faces_removed += components.faces[c];
    report.area_removed_share += total > 0 ? components.area[c] / total : 0.0;
  }
  if (report.components_removed > 0) mesh = KeepFaces(mesh, keep);

  const Aabb box = BoundingBox(mesh);
  const double max_perimeter = cleanup.max_hole_perimeter * (box.max - box.min).norm();
  for (const std::vector<uint32_t>& loop : BoundaryLoops(mesh)) {
    double perimeter = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
      perimeter += (mesh.vertices[loop[(i + 1) % loop.size()]] - mesh.vertices[loop[i]]).norm();
    }
    if (loop.size() > cleanup.max_hole_edges || perimeter > max_perimeter) {
      ++report.holes_left;
      continue;
    }
    FillLoop(mesh, loop);
    ++report.holes_closed;
  }
  return report;
}

std::string TopologyReport::Describe() const {
  return StrCat(components_removed, components_removed == 1 ? " island" : " islands", " removed (", faces_removed,
                " faces, ", Fixed(100 * area_removed_share, 2), "% of the area), ", holes_closed,
                holes_closed == 1 ? " hole" : " holes", " closed, ", holes_left,
                holes_left == 1 ? " opening" : " openings", " left open");
}

}  // namespace ulr
