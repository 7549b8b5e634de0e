// A UV sphere for tests that need a closed, consistently oriented mesh of known shape.
#pragma once

#include <cmath>
#include <numbers>

#include "io/geometry/mesh.h"

namespace ulr::testkit {

// The index of the vertex on ring r (0: south pole, rows: north pole), column c.
inline uint32_t UvSphereVertex(int rows, int columns, int r, int c) {
  return static_cast<uint32_t>(r == 0 ? 0 : r == rows ? 1 + (rows - 1) * columns : 1 + (r - 1) * columns + c % columns);
}

// `rows` rings from the south pole (each pole one vertex), faces counter-clockwise from
// outside. With `rows_kept` < rows only the faces of the lower rings: an open bowl.
inline TriangleMesh UvSphere(const Eigen::Vector3d& centre, double radius, int rows, int columns, int rows_kept = -1) {
  if (rows_kept < 0) rows_kept = rows;
  TriangleMesh mesh;
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c < ((r == 0 || r == rows) ? 1 : columns); ++c) {
      const double theta = std::numbers::pi * r / rows, phi = 2 * std::numbers::pi * c / columns;
      mesh.vertices.push_back(centre + radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                                std::sin(theta) * std::sin(phi), -std::cos(theta)));
    }
  const auto at = [&](int r, int c) { return UvSphereVertex(rows, columns, r, c); };
  for (int r = 0; r < rows_kept; ++r)
    for (int c = 0; c < columns; ++c) {
      // At the poles one triangle of each quad is degenerate and left out.
      if (r < rows - 1) mesh.faces.push_back({at(r, c), at(r + 1, c + 1), at(r + 1, c)});
      if (r > 0) mesh.faces.push_back({at(r, c), at(r, c + 1), at(r + 1, c + 1)});
    }
  return mesh;
}

}  // namespace ulr::testkit
