// Triangle meshes as plain data, plus the few geometric queries every consumer needs.
//
// The mesh is deliberately a bag of arrays (no half-edge structure): readers fill it,
// the renderer uploads it, and nothing in between needs adjacency.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "io/core/error.h"

namespace ulr {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;       // positions, double precision
  std::vector<Eigen::Vector3d> normals;        // empty, or one per vertex
  std::vector<std::array<uint8_t, 3>> colors;  // empty, or one per vertex (sRGB)
  std::vector<std::array<uint32_t, 3>> faces;  // counter-clockwise seen from outside
};

// Axis-aligned bounding box; min <= max component-wise.
struct Aabb {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

namespace internal {

// The mesh helpers index vertices through faces; a bad index is a programming or
// input error that must surface as ulr::Error, not as an out-of-bounds read.
inline void CheckFaceIndices(const TriangleMesh& mesh, const char* caller) {
  const size_t num_vertices = mesh.vertices.size();
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const uint32_t index : mesh.faces[f]) {
      if (index >= num_vertices) {
        throw Error(StrCat(caller, ": face ", f, ": vertex index ", index, " out of range (",
                           num_vertices, " vertices)"));
      }
    }
  }
}

}  // namespace internal

// Bounds of all vertices (also those no face references: a point cloud has no faces).
inline Aabb BoundingBox(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) {
    throw Error("BoundingBox: empty mesh (no vertices)");
  }
  Aabb box{mesh.vertices.front(), mesh.vertices.front()};
  for (const Eigen::Vector3d& v : mesh.vertices) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

// Appends vertex `i` of `from` to `to` (a point cloud being gathered): its position, and
// its normal and colour where `from` has them.
inline void AppendVertex(const TriangleMesh& from, size_t i, TriangleMesh& to) {
  to.vertices.push_back(from.vertices[i]);
  if (!from.normals.empty()) to.normals.push_back(from.normals[i]);
  if (!from.colors.empty()) to.colors.push_back(from.colors[i]);
}

// Per-vertex normals: the sum of the incident faces' cross products (whose length is
// twice the face area, so large faces weigh more), normalized. A vertex without any
// incident area (isolated, or only on degenerate faces) gets +z, so the result is always
// a unit vector and never NaN.
inline std::vector<Eigen::Vector3d> VertexNormals(const TriangleMesh& mesh) {
  internal::CheckFaceIndices(mesh, "VertexNormals");
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    const Eigen::Vector3d& b = mesh.vertices[face[1]];
    const Eigen::Vector3d& c = mesh.vertices[face[2]];
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);
    for (const uint32_t index : face) normals[index] += area_normal;
  }
  for (Eigen::Vector3d& n : normals) {
    // Divide by the largest component first: the squared norm of a huge (but finite)
    // sum would overflow to inf and normalize() would then return zeros.
    const double scale = n.cwiseAbs().maxCoeff();
    if (std::isfinite(scale) && scale > 0.0) {
      n /= scale;
      n.normalize();
    } else {
      n = Eigen::Vector3d::UnitZ();
    }
  }
  return normals;
}

// Total area of all faces (degenerate faces contribute zero).
inline double SurfaceArea(const TriangleMesh& mesh) {
  internal::CheckFaceIndices(mesh, "SurfaceArea");
  double twice_area = 0.0;
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    twice_area += (mesh.vertices[face[1]] - a).cross(mesh.vertices[face[2]] - a).norm();
  }
  return 0.5 * twice_area;
}

}  // namespace ulr
