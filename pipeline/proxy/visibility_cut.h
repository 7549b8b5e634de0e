// A surface from visibility, not only from points: the space between a camera and a
// point it saw is empty, so the surface lies where the rays' free space ends, also where
// there are no points at all (polished metal, plain paint). The measured points are
// tetrahedralized (3-D Delaunay, CGAL) and every tetrahedron labelled outside or inside
// by an s-t minimum cut (Boost Graph's Boykov-Kolmogorov max-flow) whose capacities are
// the rays crossing each facet (Labatut, Pons and Keriven, "Robust and efficient surface
// reconstruction from range data", CGF 2009): cutting a facet a ray crossed contradicts
// the ray. The facets between inside and outside are the surface. Space no ray crossed
// is inside, so a surface without points closes where its neighbours' rays stop; a
// caller's region test (the visual hull) adds what masks know: outside beyond it, a weak
// pull inside within it.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/mesh.h"
#include "pipeline/colmap/poisson_proxy.h"

namespace ulr {

// What a caller knows of a place without rays: the visual hull says outside or inside.
enum class SpaceEvidence : uint8_t { kUnknown, kInside, kOutside };
// One answer per point, in order (batched, so a hull lookup can run once over all).
using SpaceTest = std::function<std::vector<SpaceEvidence>(const std::vector<Eigen::Vector3d>& points)>;

struct VisibilityCutOptions {
  // Depth uncertainty of a measured point, world units: a ray's free-space evidence
  // fades over this distance before its point (1 - exp(-d^2 / 2 sigma^2)), and the
  // point's inside evidence is taken this far behind it. 0: 1% of the points' bounding
  // radius.
  double sigma = 0.0;
  double ray_weight = 1.0;      // capacity one ray adds to each facet it crosses (alpha_vis)
  // Capacity pulling a tetrahedron the region test calls inside towards inside: below one
  // ray's weight, so a single ray through it still carves it. (Scaled by the cell's
  // volume instead it measured worse: docs/benchmarks.md, "A surface from visibility".)
  double inside_weight = 0.25;
  // Surface regularity: each facet costs this times its area over the points' median
  // spacing squared to cut, so that among cuts the evidence cannot tell apart (space no
  // ray saw), the smaller surface wins.
  double area_weight = 0.02;
  size_t max_rays_per_point = 16;  // cameras per point used, spread over its track (0: every one)
  int smoothing_rounds = 4;        // Taubin smoothing (lambda 0.5, mu -0.53) of the surface found
  void Check() const;              // throws ulr::Error naming the bad option
};

struct VisibilityCutInputs {
  std::vector<SeenPoint> points;               // measured points and the cameras that saw them
  std::vector<Eigen::Vector3d> unseen_points;  // samples without rays (the hull's outline), or none
  SpaceTest region;                            // may be empty: no region known
};

struct VisibilityCut {
  TriangleMesh mesh;        // the surface, oriented outwards (towards the free space)
  size_t tetrahedra = 0;    // finite cells
  size_t rays = 0;
  size_t inside = 0;        // finite cells labelled inside
  double sigma = 0.0;       // as used
  std::string Describe() const;  // "visibility cut (2,318 points, 24,410 rays, 14,902 tetrahedra, ...)"
};

// Throws ulr::Error when fewer than 4 points are given, or no space is left inside (flat
// points, or every cell seen through).
VisibilityCut CutByVisibility(const VisibilityCutInputs& in, const VisibilityCutOptions& options = {});

// Taubin's lambda|mu smoothing (signal processing on the mesh, SIGGRAPH 1995): shrinks
// nothing on the whole, takes out the jitter of surfaces through noisy points.
void TaubinSmooth(TriangleMesh& mesh, int rounds, double lambda = 0.5, double mu = -0.53);

}  // namespace ulr
