// The inner wall of an open shell (a bowl, a cape, a jug's mouth). The visual hull and
// the points on the outside give a proxy of the outer wall only; through the opening
// the photos see the inner wall, which lies one wall thickness inside it. Rendered on
// the back of the outer sheet instead, the inside ghosts by that thickness (on the
// synthetic bowl, 3-5% of the radius: docs/benchmarks.md, "The inner wall").
//
// The evidence is the measured points that lie just behind an open sheet and were seen
// by cameras looking at the sheet's back: no camera sees that through a solid, so the
// sheet there is a shell and the points are its other side. Where there is such
// evidence, each open component of the proxy gets an inner sheet, offset inwards by
// the thickness the points measure nearby, joined to the outer sheet along its rims.
// First the rims are cut back through free space: the surface Poisson lays over the
// opening survives a silhouette clip near the rim (on the synthetic bowl, a band 2-10%
// of the radius wide), and it would hide the inner wall from the views looking in.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "io/geometry/mesh.h"
#include "pipeline/colmap/poisson_proxy.h"

namespace ulr {

struct InnerWallOptions {
  // Thicker than this share of the mesh's bounding-box diagonal, a point behind the
  // sheet is not its other side (a shell, not a solid with stray points in it).
  double max_thickness_share = 0.03;
  // Nearer than this share, the point is on the sheet (the surface's own wander).
  double min_thickness_share = 0.002;
  // The inner sheet is built only on this much evidence: stray matches behind the
  // surface of a solid are a handful, a shell's inner wall gives hundreds.
  size_t min_points = 30;
  // ... and only where this share of the points near the open sheet's back are such
  // points (the rest see the front).
  double min_share = 0.05;
  // A vertex's offset: the median thickness of the points within this share of the
  // diagonal, else within twice or four times it, else the median of all (walls vary
  // slowly; the points are sparse).
  double neighbourhood_share = 0.05;
};

struct InnerWallReport {
  size_t points_behind = 0;      // points seen through the back of an open sheet
  size_t faces_cut = 0;          // faces of the rims cut back through free space
  size_t components = 0;         // open components that got an inner sheet
  size_t rims = 0;               // boundary loops joined to their inner copy
  double median_thickness = 0;   // world units
  double thickness_share = 0;    // of the bounding-box diagonal
  std::string skipped;           // why no inner wall was added, if none was
  std::string Describe() const;  // "inner wall: 412 points seen behind the open sheet, ..."
};

// Adds the inner sheet to `mesh` (faces counter-clockwise seen from outside, as every
// mesh here) in place. `free_space` flags faces in space the photos see through (empty:
// no rim is cut back); the faces it flags that a walk from a rim reaches go before the
// inner sheet is made, and the islands and small holes that leaves are cleaned up
// (CleanTopology). Closed components and meshes without evidence are left as they are,
// and the report says why.
InnerWallReport AddInnerWalls(TriangleMesh& mesh, const std::vector<SeenPoint>& points,
                              const CentroidTest& free_space = {}, const InnerWallOptions& options = {});

}  // namespace ulr
