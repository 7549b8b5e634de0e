// Checks on meshes that several tests make.
#pragma once

#include <map>
#include <utility>

#include "io/geometry/mesh.h"

namespace ulr::testkit {

// Directed edges without their twin: 0 for a closed, consistently oriented surface.
inline size_t UnpairedEdges(const TriangleMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
  size_t unpaired = 0;
  for (const auto& [e, n] : edges) unpaired += n != 1 || !edges.contains({e.second, e.first});
  return unpaired;
}

}  // namespace ulr::testkit
