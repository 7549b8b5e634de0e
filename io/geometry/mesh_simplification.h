// A mesh simplified to at most a given number of faces (quadric edge collapse,
// meshoptimizer's meshopt_simplify), with the error it made. The lumigraph needs a proxy,
// not a survey: a photogrammetry model of millions of faces costs its depth maps and
// every frame without changing which photo a pixel blends.
#pragma once

#include <cstddef>

#include "io/geometry/mesh.h"

namespace ulr {

struct SimplifiedMesh {
  TriangleMesh mesh;          // faces of the input, collapsed; vertices a subset of the input's
  size_t faces_before = 0;
  double error = 0.0;         // the largest deviation the collapses introduced (meshoptimizer's
                              // quadric estimate), in the mesh's units
  bool simplified = false;    // false: the input had no more faces than asked (returned as it is)
};

// Collapses edges until at most `max_faces` faces remain (the vertices keep their
// attributes: normals and colours follow the kept vertices). Positions are re-centred in
// double before meshoptimizer sees them as float. Throws ulr::Error for a face index out
// of range or max_faces == 0.
SimplifiedMesh SimplifyMesh(const TriangleMesh& mesh, size_t max_faces);

}  // namespace ulr
