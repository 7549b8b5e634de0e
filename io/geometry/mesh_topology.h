// How a mesh's faces hang together: connected components, boundary loops, and the two
// clean-ups a proxy needs (dropping islands, closing small holes). A Poisson surface
// from real points carries both: islands where stray matches clustered (above a cape,
// in the room), holes where a trim or a clip cut faces out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/geometry/mesh.h"

namespace ulr {

// The faces whose flag is set, and the vertices they use (normals and colours follow).
TriangleMesh KeepFaces(const TriangleMesh& mesh, const std::vector<bool>& keep);

// A component label per face: faces sharing a vertex share a label, 0..count-1, the
// largest component (by area) first.
struct FaceComponents {
  std::vector<uint32_t> label;  // per face
  std::vector<double> area;     // per component, descending
  std::vector<size_t> faces;    // per component
};
FaceComponents ConnectedComponents(const TriangleMesh& mesh);

// The closed loops of boundary edges (edges of one face only), each as vertices in
// order, oriented like the faces that own them, each vertex once: where boundaries meet
// at a vertex (a pinch) they are split into simple loops there.
std::vector<std::vector<uint32_t>> BoundaryLoops(const TriangleMesh& mesh);

// The faces of `through` (a flag per face) that a walk from the mesh's boundary reaches
// stepping only on such faces (faces sharing a vertex are neighbours): a region that
// touches an opening, as opposed to islands of flagged faces inside the surface.
std::vector<bool> FacesReachedFromBoundary(const TriangleMesh& mesh, const std::vector<bool>& through);

struct TopologyCleanup {
  double min_component_share = 0.02;  // islands smaller than this share of the largest's area go
  size_t max_hole_edges = 48;          // holes with more edges than this stay open
  double max_hole_perimeter = 0.1;     // ... or longer than this share of the mesh's diagonal
};

struct TopologyReport {
  size_t components_removed = 0;
  size_t faces_removed = 0;
  double area_removed_share = 0.0;  // of the whole mesh's area
  size_t holes_closed = 0;
  size_t holes_left = 0;            // boundary loops too large to be holes (openings)
  std::string Describe() const;     // "2 islands removed (0.4% of the area), 3 holes closed, 1 opening kept"
};

// Drops components under `cleanup.min_component_share` of the largest's area, then closes
// every boundary loop within the hole limits with a fan around its centroid (new faces
// oriented like the mesh). Openings a true object has (a bowl's rim, a jug's mouth) are
// longer than a small hole and stay.
TopologyReport CleanTopology(TriangleMesh& mesh, const TopologyCleanup& cleanup = {});

}  // namespace ulr
