#include "pipeline/proxy/inner_walls.h"

#include <algorithm>
#include <optional>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/statistics.h"
#include "io/geometry/cell_lattice.h"
#include "io/geometry/mesh_topology.h"

namespace ulr {
namespace {


double MedianEdgeLength(const TriangleMesh& mesh) {
  std::vector<double> lengths;
  lengths.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) lengths.push_back((mesh.vertices[f[1]] - mesh.vertices[f[0]]).norm());
  return Median(std::move(lengths));
}

// Per vertex, whether it belongs to a component with a boundary (an open sheet);
// `count`: how many such components.
std::vector<bool> VerticesOfOpenComponents(const TriangleMesh& mesh, const std::vector<std::vector<uint32_t>>& loops,
                                           size_t* count) {
  const FaceComponents components = ConnectedComponents(mesh);
  std::vector<uint32_t> component_of(mesh.vertices.size(), UINT32_MAX);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const uint32_t v : mesh.faces[f]) component_of[v] = components.label[f];
  }
  std::vector<bool> open_component(components.area.size(), false);
  for (const auto& loop : loops) {
    for (const uint32_t v : loop) open_component[component_of[v]] = true;
  }
  *count = static_cast<size_t>(std::count(open_component.begin(), open_component.end(), true));
  std::vector<bool> open(mesh.vertices.size(), false);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    open[v] = component_of[v] != UINT32_MAX && open_component[component_of[v]];
  }
  return open;
}

// A measured point read against the open sheet nearest to it.
struct PointAgainstSheet {
  bool near = false;    // an open vertex lies within the thickest wall
  bool behind = false;  // ... and the point is its other side
  double depth = 0.0;   // how far behind the sheet, along its normal
};

PointAgainstSheet ReadAgainstSheet(const SeenPoint& point, const std::vector<Eigen::Vector3d>& sheet,
                                   const std::vector<Eigen::Vector3d>& normals, const PointBuckets& buckets,
                                   double min_depth, double spacing) {
  PointAgainstSheet read;
  const std::optional<uint32_t> nearest = buckets.NearestWithin(point.xyz);
  if (!nearest) return read;
  read.near = true;
  const Eigen::Vector3d& v = sheet[*nearest];
  const Eigen::Vector3d& n = normals[*nearest];
  const Eigen::Vector3d offset = point.xyz - v;
  const double along = offset.dot(n);
  // Straight across the wall (the nearest vertex may sit half a spacing aside).
  const double aside = (offset - along * n).norm();
  if (!(along < -min_depth) || aside > std::max(-along, spacing)) return read;
  size_t from_behind = 0;
  for (const Eigen::Vector3d& c : point.seen_from) from_behind += n.dot(c - v) < 0.0;
  // Most of its cameras look at the sheet's back: through a solid none could.
  read.behind = 2 * from_behind > point.seen_from.size();
  read.depth = -along;
  return read;
}

// Each open vertex's offset: the median depth of the points within `neighbourhood` of
// it, else within twice and four times that (the points are sparse: a few per
// neighbourhood), else `fallback`.
std::vector<double> OffsetsAt(const std::vector<Eigen::Vector3d>& sheet, const std::vector<Eigen::Vector3d>& behind,
                              const std::vector<double>& depths, double neighbourhood, double fallback) {
  const std::vector<PointBuckets> widening = {PointBuckets(behind, neighbourhood),
                                              PointBuckets(behind, 2 * neighbourhood),
                                              PointBuckets(behind, 4 * neighbourhood)};
  std::vector<double> offsets(sheet.size(), fallback);
  for (size_t i = 0; i < sheet.size(); ++i) {
    for (const PointBuckets& buckets : widening) {
      const std::vector<uint32_t> near = buckets.AllWithin(sheet[i]);
      if (near.empty()) continue;
      std::vector<double> local;
      local.reserve(near.size());
      for (const uint32_t j : near) local.push_back(depths[j]);
      offsets[i] = Median(std::move(local));
      break;
    }
  }
  return offsets;
}

// The open sheet's vertices (those of components with a rim), renumbered, with normals.
struct OpenSheet {
  std::vector<uint32_t> index;   // per mesh vertex: its place in the sheet, or UINT32_MAX
  std::vector<uint32_t> vertex;  // per sheet vertex: the mesh vertex
  std::vector<Eigen::Vector3d> positions, normals;
  std::vector<std::vector<uint32_t>> rims;
  size_t components = 0;  // connected components with a rim
};

OpenSheet OpenSheetOf(const TriangleMesh& mesh) {
  OpenSheet sheet;
  sheet.rims = BoundaryLoops(mesh);
  const std::vector<Eigen::Vector3d> normals = VertexNormals(mesh);
  const std::vector<bool> open = VerticesOfOpenComponents(mesh, sheet.rims, &sheet.components);
  sheet.index.assign(mesh.vertices.size(), UINT32_MAX);
  for (uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!open[v]) continue;
    sheet.index[v] = static_cast<uint32_t>(sheet.vertex.size());
    sheet.vertex.push_back(v);
    sheet.positions.push_back(mesh.vertices[v]);
    sheet.normals.push_back(normals[v]);
  }
  return sheet;
}

// Faces flagged as free space that a walk from a rim reaches, removed; then islands
// and small holes cleaned up. Returns the faces cut.
size_t CutRimsBackThroughFreeSpace(TriangleMesh& mesh, const CentroidTest& free_space) {
  if (!free_space) return 0;
  const std::vector<bool> reached = FacesReachedFromBoundary(mesh, free_space(FaceCentroids(mesh)));
  const size_t cut = static_cast<size_t>(std::count(reached.begin(), reached.end(), true));
  if (cut == 0) return 0;
  std::vector<bool> keep(reached.size());
  for (size_t f = 0; f < keep.size(); ++f) keep[f] = !reached[f];
  mesh = KeepFaces(mesh, keep);
  CleanTopology(mesh);
  return cut;
}

// The inner copy of the open sheet: vertices after the mesh's own, faces reversed (so
// that they face the cavity), and each rim edge a->b (oriented like its outer face) with
// its inner copy b'->a' closed by the quad b, a, a', b', so every edge has its two
// faces, opposite ways.
void AddInnerSheet(TriangleMesh& mesh, const OpenSheet& sheet, const std::vector<double>& offsets) {
  const uint32_t first_inner = static_cast<uint32_t>(mesh.vertices.size());
  for (size_t i = 0; i < sheet.vertex.size(); ++i) {
    mesh.vertices.push_back(sheet.positions[i] - offsets[i] * sheet.normals[i]);
    if (!mesh.normals.empty()) mesh.normals.push_back(-sheet.normals[i]);
    if (!mesh.colors.empty()) mesh.colors.push_back(mesh.colors[sheet.vertex[i]]);
  }
  const auto inner = [&](uint32_t v) { return first_inner + sheet.index[v]; };
  const size_t outer_faces = mesh.faces.size();
  for (size_t f = 0; f < outer_faces; ++f) {
    const auto face = mesh.faces[f];
    if (sheet.index[face[0]] == UINT32_MAX) continue;
    mesh.faces.push_back({inner(face[0]), inner(face[2]), inner(face[1])});
  }
  for (const auto& rim : sheet.rims) {
    for (size_t k = 0; k < rim.size(); ++k) {
      const uint32_t a = rim[k], b = rim[(k + 1) % rim.size()];
      mesh.faces.push_back({b, a, inner(a)});
      mesh.faces.push_back({b, inner(a), inner(b)});
    }
  }
}

}  // namespace

std::string InnerWallReport::Describe() const {
  if (!skipped.empty()) return "no inner wall (" + skipped + ")";
  return StrCat("inner wall: ", points_behind, " points seen behind the open sheet; rims cut back by ", faces_cut,
                " faces through free space; ", components, components == 1 ? " component" : " components",
                " given an inner sheet ", Fixed(100.0 * thickness_share, 2), "% of the diagonal inside (median), ",
                rims, rims == 1 ? " rim" : " rims", " joined");
}

InnerWallReport AddInnerWalls(TriangleMesh& mesh, const std::vector<SeenPoint>& points,
                              const CentroidTest& free_space, const InnerWallOptions& options) {
  InnerWallReport report;
  if (mesh.faces.empty() || points.empty()) {
    report.skipped = "no mesh or no points";
    return report;
  }
  OpenSheet sheet = OpenSheetOf(mesh);
  if (sheet.rims.empty()) {
    report.skipped = "the proxy is closed";
    return report;
  }
  const Aabb box = BoundingBox(mesh);
  const double diagonal = (box.max - box.min).norm();
  const PointBuckets sheet_buckets(sheet.positions, options.max_thickness_share * diagonal);
  const double spacing = MedianEdgeLength(mesh);
  size_t near = 0;
  std::vector<Eigen::Vector3d> behind;
  std::vector<double> depths;
  for (const SeenPoint& point : points) {
    const PointAgainstSheet read = ReadAgainstSheet(point, sheet.positions, sheet.normals, sheet_buckets,
                                                    options.min_thickness_share * diagonal, spacing);
    near += read.near;
    if (!read.behind) continue;
    behind.push_back(point.xyz);
    depths.push_back(read.depth);
  }
  report.points_behind = behind.size();
  if (behind.size() < options.min_points ||
      static_cast<double>(behind.size()) < options.min_share * static_cast<double>(near)) {
    report.skipped = StrCat(behind.size(), " of the ", near,
                            " points near the open sheet seen behind it: too few for a shell");
    return report;
  }
  report.median_thickness = Median(depths);
  report.thickness_share = report.median_thickness / diagonal;

  report.faces_cut = CutRimsBackThroughFreeSpace(mesh, free_space);
  if (report.faces_cut > 0) sheet = OpenSheetOf(mesh);
  const std::vector<double> offsets =
      OffsetsAt(sheet.positions, behind, depths, options.neighbourhood_share * diagonal, report.median_thickness);
  AddInnerSheet(mesh, sheet, offsets);
  report.components = sheet.components;
  report.rims = sheet.rims.size();
  return report;
}

}  // namespace ulr
