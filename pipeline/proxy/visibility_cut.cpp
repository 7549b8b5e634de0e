#include "pipeline/proxy/visibility_cut.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>

#include "io/core/error.h"
#include "io/core/format.h"
#include "pipeline/progress.h"

namespace ulr {
namespace {

using Eigen::Vector3d;

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, Kernel>;  // the site's index
using CellBase = CGAL::Triangulation_cell_base_with_info_3<uint32_t, Kernel,
                                                           CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using DataStructure = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, DataStructure>;
using CgalPoint = Delaunay::Point;
using VertexHandle = Delaunay::Vertex_handle;
using CellHandle = Delaunay::Cell_handle;

// What a vertex of the triangulation stands for. Cameras and the far box are vertices
// too, so every ray starts at a vertex inside the triangulation's hull and the cells
// round a camera are known empty.
enum class SiteKind : uint8_t { kMeasured, kUnseen, kCamera, kBox };

struct Sites {
  std::vector<Vector3d> position;  // re-centred: CGAL's constructions are in double
  std::vector<SiteKind> kind;
  uint32_t Add(const Vector3d& p, SiteKind k) {
    position.push_back(p);
    kind.push_back(k);
    return static_cast<uint32_t>(position.size() - 1);
  }
  bool OnSurface(uint32_t i) const { return kind[i] == SiteKind::kMeasured || kind[i] == SiteKind::kUnseen; }
};

CgalPoint ToCgal(const Vector3d& p) { return CgalPoint(p.x(), p.y(), p.z()); }
Vector3d ToEigen(const CgalPoint& p) { return Vector3d(p.x(), p.y(), p.z()); }

// One ray: the camera site and the measured point's site.
struct Ray {
  uint32_t camera = 0;
  uint32_t point = 0;
};

// The sites (points, samples, camera centres, a far box) and the rays, re-centred on the
// measured points' centroid.
struct Scene {
  Sites sites;
  std::vector<Ray> rays;
  Vector3d centre = Vector3d::Zero();
  double radius = 0.0;  // of the measured points about the centre
};

Scene GatherSites(const VisibilityCutInputs& in, size_t max_rays_per_point) {
  Scene scene;
  for (const SeenPoint& p : in.points) scene.centre += p.xyz;
  scene.centre /= static_cast<double>(in.points.size());
  for (const SeenPoint& p : in.points) scene.radius = std::max(scene.radius, (p.xyz - scene.centre).norm());
  std::map<std::array<double, 3>, uint32_t> camera_site;
  std::vector<uint32_t> point_site;
  for (const SeenPoint& p : in.points) point_site.push_back(scene.sites.Add(p.xyz - scene.centre, SiteKind::kMeasured));
  for (const Vector3d& p : in.unseen_points) scene.sites.Add(p - scene.centre, SiteKind::kUnseen);
  for (size_t i = 0; i < in.points.size(); ++i) {
    const std::vector<Vector3d>& cameras = in.points[i].seen_from;
    const size_t n = cameras.size();
    const size_t used = max_rays_per_point == 0 ? n : std::min(n, max_rays_per_point);
    for (size_t k = 0; k < used; ++k) {
      const Vector3d& c = cameras[k * n / used];  // spread over the track
      const auto [it, added] = camera_site.try_emplace({c.x(), c.y(), c.z()}, 0u);
      if (added) it->second = scene.sites.Add(c - scene.centre, SiteKind::kCamera);
      scene.rays.push_back({it->second, point_site[i]});
    }
  }
  // A box well beyond everything: the cells that reach it are the room, outside.
  Vector3d lo = scene.sites.position.front(), hi = lo;
  for (const Vector3d& p : scene.sites.position) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vector3d pad = Vector3d::Constant(0.5 * (hi - lo).maxCoeff() + 1e-6 * std::max(1.0, scene.radius));
  lo -= pad;
  hi += pad;
  for (int corner = 0; corner < 8; ++corner) {
    scene.sites.Add(Vector3d(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(), corner & 4 ? hi.z() : lo.z()),
                    SiteKind::kBox);
  }
  return scene;
}

// The triangulation, with each site's vertex (a site that coincides with an earlier one
// shares its vertex) and an index per cell, finite or not.
struct Tetrahedralization {
  Delaunay delaunay;
  std::vector<VertexHandle> vertex_of_site;
  std::vector<CellHandle> cells;
};

void Tetrahedralize(const Sites& sites, Tetrahedralization& t) {
  std::vector<std::pair<CgalPoint, uint32_t>> input;
  input.reserve(sites.position.size());
  for (uint32_t i = 0; i < sites.position.size(); ++i) input.emplace_back(ToCgal(sites.position[i]), i);
  t.delaunay.insert(input.begin(), input.end());
  if (t.delaunay.dimension() < 3) throw Error("visibility cut: the sites are coplanar: no tetrahedra");
  t.vertex_of_site.assign(sites.position.size(), VertexHandle());
  for (auto v = t.delaunay.finite_vertices_begin(); v != t.delaunay.finite_vertices_end(); ++v) {
    t.vertex_of_site[v->info()] = v;
  }
  for (uint32_t i = 0; i < sites.position.size(); ++i) {
    if (t.vertex_of_site[i] == VertexHandle()) t.vertex_of_site[i] = t.delaunay.nearest_vertex(ToCgal(sites.position[i]));
  }
  for (auto c = t.delaunay.all_cells_begin(); c != t.delaunay.all_cells_end(); ++c) {
    c->info() = static_cast<uint32_t>(t.cells.size());
    t.cells.push_back(c);
  }
}

// Capacities of the s-t graph: per cell its four directed facets (towards neighbour i)
// and its links to the source (outside) and the sink (inside).
struct CutCapacities {
  std::vector<double> facet;   // 4 per cell
  std::vector<double> source;  // per cell
  std::vector<double> sink;    // per cell
  explicit CutCapacities(size_t cells) : facet(4 * cells, 0.0), source(cells, 0.0), sink(cells, 0.0) {}
};

bool TouchesRoom(const Tetrahedralization& t, const Sites& sites, const CellHandle& c) {
  if (t.delaunay.is_infinite(c)) return true;
  for (int i = 0; i < 4; ++i) {
    const SiteKind k = sites.kind[c->vertex(i)->info()];
    if (k == SiteKind::kCamera || k == SiteKind::kBox) return true;
  }
  return false;
}

Vector3d CellCentroid(const CellHandle& c) {
  Vector3d sum = Vector3d::Zero();
  for (int i = 0; i < 4; ++i) sum += ToEigen(c->vertex(i)->point());
  return 0.25 * sum;
}

Vector3d FacetCentroid(const CellHandle& c, int i) {
  Vector3d sum = Vector3d::Zero();
  for (int k = 1; k < 4; ++k) sum += ToEigen(c->vertex((i + k) & 3)->point());
  return sum / 3.0;
}

// Walks each ray from its camera to its point: each facet crossed on the way gets the
// ray's weight, faded within sigma of the point (where the point itself may lie), and the
// cell just behind the point is pulled inside.
void AddRays(const Scene& scene, const Tetrahedralization& t, double sigma, double weight, CutCapacities& cap) {
  Progress progress("visibility cut: rays", scene.rays.size());
  const double two_sigma2 = 2.0 * sigma * sigma;
  for (const Ray& ray : scene.rays) {
    progress.Advance();
    const VertexHandle from = t.vertex_of_site[ray.camera], to = t.vertex_of_site[ray.point];
    if (from == to) continue;
    const Vector3d c = ToEigen(from->point()), x = ToEigen(to->point());
    const double length = (x - c).norm();
    const Vector3d direction = (x - c) / length;
    CellHandle previous;
    for (auto it = t.delaunay.segment_traverser_cells_begin(from, to); it != t.delaunay.segment_traverser_cells_end();
         ++it) {
      const CellHandle cell = it;
      int facet = 0;
      if (previous != CellHandle() && previous->has_neighbor(cell, facet)) {
        const double before = length - (FacetCentroid(previous, facet) - c).dot(direction);
        if (before > 0.0) cap.facet[4 * previous->info() + facet] += weight * -std::expm1(-before * before / two_sigma2);
      }
      previous = cell;
    }
    const CellHandle behind = t.delaunay.locate(ToCgal(x + sigma * direction), previous);
    if (!t.delaunay.is_infinite(behind)) cap.sink[behind->info()] += weight;
  }
}

double MedianSurfaceEdge(const Tetrahedralization& t, const Sites& sites) {
  std::vector<double> lengths;
  for (auto e = t.delaunay.finite_edges_begin(); e != t.delaunay.finite_edges_end(); ++e) {
    const VertexHandle a = e->first->vertex(e->second), b = e->first->vertex(e->third);
    if (sites.OnSurface(a->info()) && sites.OnSurface(b->info())) {
      lengths.push_back((ToEigen(a->point()) - ToEigen(b->point())).norm());
    }
  }
  if (lengths.empty()) return 1.0;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return std::max(lengths[lengths.size() / 2], 1e-12);
}

// The room's cells are outside for certain; the region test's outside nearly so, and its
// inside pulls weakly; every facet costs its area.
void AddPriors(const Scene& scene, const Tetrahedralization& t, const SpaceTest& region,
               const VisibilityCutOptions& options, double certain, CutCapacities& cap) {
  std::vector<uint32_t> asked;
  std::vector<Vector3d> centroids;
  for (const CellHandle& c : t.cells) {
    if (TouchesRoom(t, scene.sites, c)) {
      cap.source[c->info()] = certain;
    } else if (region) {
      asked.push_back(c->info());
      centroids.push_back(CellCentroid(c) + scene.centre);
    }
  }
  if (region) {
    const std::vector<SpaceEvidence> evidence = region(centroids);
    if (evidence.size() != centroids.size()) throw Error("visibility cut: the region test answered for the wrong count");
    for (size_t k = 0; k < asked.size(); ++k) {
      if (evidence[k] == SpaceEvidence::kOutside) cap.source[asked[k]] += 100.0 * options.ray_weight;
      if (evidence[k] == SpaceEvidence::kInside) cap.sink[asked[k]] += options.inside_weight;
    }
  }
  if (options.area_weight <= 0.0) return;
  const double spacing = MedianSurfaceEdge(t, scene.sites);
  for (const CellHandle& c : t.cells) {
    if (t.delaunay.is_infinite(c)) continue;
    for (int i = 0; i < 4; ++i) {
      const Vector3d a = ToEigen(c->vertex((i + 1) & 3)->point()), b = ToEigen(c->vertex((i + 2) & 3)->point()),
                     d = ToEigen(c->vertex((i + 3) & 3)->point());
      cap.facet[4 * c->info() + i] += options.area_weight * 0.5 * (b - a).cross(d - a).norm() / (spacing * spacing);
    }
  }
}

// The minimum cut: true per cell on the sink's side (inside). Cells no evidence reaches
// from the source stay inside.
std::vector<bool> InsideCells(const Tetrahedralization& t, const CutCapacities& cap) {
  using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
  using Graph = boost::adjacency_list<
      boost::vecS, boost::vecS, boost::directedS,
      boost::property<boost::vertex_color_t, boost::default_color_type,
                      boost::property<boost::vertex_distance_t, long,
                                      boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>,
      boost::property<boost::edge_capacity_t, double,
                      boost::property<boost::edge_residual_capacity_t, double,
                                      boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;
  const size_t n = t.cells.size();
  Graph graph(n + 2);
  const auto source = static_cast<Graph::vertex_descriptor>(n), sink = static_cast<Graph::vertex_descriptor>(n + 1);
  auto capacity = boost::get(boost::edge_capacity, graph);
  auto reverse = boost::get(boost::edge_reverse, graph);
  const auto add_pair = [&](size_t a, size_t b, double ab, double ba) {
    const auto forward = boost::add_edge(a, b, graph).first, backward = boost::add_edge(b, a, graph).first;
    capacity[forward] = ab;
    capacity[backward] = ba;
    reverse[forward] = backward;
    reverse[backward] = forward;
  };
  for (const CellHandle& c : t.cells) {
    const size_t a = c->info();
    for (int i = 0; i < 4; ++i) {
      const CellHandle neighbour = c->neighbor(i);
      const size_t b = neighbour->info();
      if (a < b) add_pair(a, b, cap.facet[4 * a + i], cap.facet[4 * b + neighbour->index(c)]);
    }
    if (cap.source[a] > 0.0) add_pair(source, a, cap.source[a], 0.0);
    if (cap.sink[a] > 0.0) add_pair(a, sink, cap.sink[a], 0.0);
  }
  boost::boykov_kolmogorov_max_flow(graph, source, sink);
  const auto color = boost::get(boost::vertex_color, graph);
  std::vector<bool> inside(n);
  for (size_t a = 0; a < n; ++a) inside[a] = color[a] != color[source];
  return inside;
}

// The facets between inside and outside, each oriented away from its inside cell, over
// the surface sites they use.
TriangleMesh SurfaceBetween(const Scene& scene, const Tetrahedralization& t, const std::vector<bool>& inside) {
  TriangleMesh mesh;
  std::vector<uint32_t> vertex_of_site(scene.sites.position.size(), std::numeric_limits<uint32_t>::max());
  const auto vertex = [&](const VertexHandle& v) {
    uint32_t& index = vertex_of_site[v->info()];
    if (index == std::numeric_limits<uint32_t>::max()) {
      index = static_cast<uint32_t>(mesh.vertices.size());
      mesh.vertices.push_back(ToEigen(v->point()) + scene.centre);
    }
    return index;
  };
  for (const CellHandle& c : t.cells) {
    if (!inside[c->info()] || t.delaunay.is_infinite(c)) continue;
    for (int i = 0; i < 4; ++i) {
      if (inside[c->neighbor(i)->info()]) continue;
      std::array<VertexHandle, 3> corner = {c->vertex((i + 1) & 3), c->vertex((i + 2) & 3), c->vertex((i + 3) & 3)};
      if (!std::all_of(corner.begin(), corner.end(), [&](const VertexHandle& v) { return scene.sites.OnSurface(v->info()); })) {
        continue;
      }
      const Vector3d a = ToEigen(corner[0]->point()), b = ToEigen(corner[1]->point()), d = ToEigen(corner[2]->point());
      if ((b - a).cross(d - a).dot(ToEigen(c->vertex(i)->point()) - a) > 0.0) std::swap(corner[1], corner[2]);
      mesh.faces.push_back({vertex(corner[0]), vertex(corner[1]), vertex(corner[2])});
    }
  }
  return mesh;
}

}  // namespace

void VisibilityCutOptions::Check() const {
  const auto finite_non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!finite_non_negative(sigma)) throw Error(StrCat("visibility cut: sigma must be >= 0 (got ", sigma, ")"));
  if (!(std::isfinite(ray_weight) && ray_weight > 0.0)) {
    throw Error(StrCat("visibility cut: ray_weight must be > 0 (got ", ray_weight, ")"));
  }
  if (!finite_non_negative(inside_weight)) {
    throw Error(StrCat("visibility cut: inside_weight must be >= 0 (got ", inside_weight, ")"));
  }
  if (!finite_non_negative(area_weight)) {
    throw Error(StrCat("visibility cut: area_weight must be >= 0 (got ", area_weight, ")"));
  }
  if (smoothing_rounds < 0) throw Error(StrCat("visibility cut: smoothing_rounds must be >= 0 (got ", smoothing_rounds, ")"));
}

std::string VisibilityCut::Describe() const {
  return StrCat("visibility cut (", rays, " rays, ", tetrahedra, " tetrahedra, ",
                inside, " inside; ", mesh.faces.size(), " faces)");
}

VisibilityCut CutByVisibility(const VisibilityCutInputs& in, const VisibilityCutOptions& options) {
  options.Check();
  if (in.points.size() < 4) throw Error(StrCat("visibility cut: ", in.points.size(), " points: at least 4 are needed"));
  const Scene scene = GatherSites(in, options.max_rays_per_point);
  Tetrahedralization t;
  Tetrahedralize(scene.sites, t);
  VisibilityCut out;
  out.sigma = options.sigma > 0.0 ? options.sigma : 0.01 * std::max(scene.radius, 1e-12);
  out.rays = scene.rays.size();
  out.tetrahedra = t.delaunay.number_of_finite_cells();
  CutCapacities cap(t.cells.size());
  AddRays(scene, t, out.sigma, options.ray_weight, cap);
  // Larger than any cut could cost: every ray's weight on every facet it crossed.
  const double certain = 1.0 + 4.0 * std::accumulate(cap.facet.begin(), cap.facet.end(), 0.0) +
                         100.0 * options.ray_weight * static_cast<double>(t.cells.size());
  AddPriors(scene, t, in.region, options, certain, cap);
  const std::vector<bool> inside = InsideCells(t, cap);
  for (const CellHandle& c : t.cells) out.inside += inside[c->info()] && !t.delaunay.is_infinite(c);
  out.mesh = SurfaceBetween(scene, t, inside);
  if (out.mesh.faces.empty()) {
    throw Error(StrCat("visibility cut: no surface: the rays leave no space inside (", in.points.size(),
                       " points, flat or all seen through)"));
  }
  TaubinSmooth(out.mesh, options.smoothing_rounds);
  out.mesh.normals = VertexNormals(out.mesh);
  return out;
}

void TaubinSmooth(TriangleMesh& mesh, int rounds, double lambda, double mu) {
  if (rounds <= 0 || mesh.faces.empty()) return;
  internal::CheckFaceIndices(mesh, "TaubinSmooth");
  std::vector<std::vector<uint32_t>> neighbours(mesh.vertices.size());
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      neighbours[f[k]].push_back(f[(k + 1) % 3]);
      neighbours[f[k]].push_back(f[(k + 2) % 3]);
    }
  }
  for (auto& n : neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  std::vector<Vector3d> moved(mesh.vertices.size());
  const auto step = [&](double factor) {
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (neighbours[v].empty()) {
        moved[v] = mesh.vertices[v];
        continue;
      }
      Vector3d mean = Vector3d::Zero();
      for (const uint32_t n : neighbours[v]) mean += mesh.vertices[n];
      mean /= static_cast<double>(neighbours[v].size());
      moved[v] = mesh.vertices[v] + factor * (mean - mesh.vertices[v]);
    }
    mesh.vertices.swap(moved);
  };
  for (int r = 0; r < rounds; ++r) {
    step(lambda);
    step(mu);
  }
}

}  // namespace ulr
