#include "pipeline/proxy/sparse_proxy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/geometry/mesh_topology.h"
#include "io/geometry/voxel_grid.h"
#include "pipeline/progress.h"
#include "pipeline/proxy/floor_plane.h"
#include "pipeline/proxy/inner_walls.h"
#include "pipeline/proxy/proxy_points.h"
#include "pipeline/proxy/visibility_cut.h"
#include "pipeline/proxy/visual_hull.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// Masks the others overruled are worth a look: a mask that cuts into the object still
// gates that photo's weight in the bundle, so the render there shows the cut.
void WarnOfOverruledMasks(const VisualHull& hull, const std::string& command) {
  if (hull.overruled.empty() || Progress::Quiet()) return;
  std::string names;
  for (size_t i = 0; i < hull.overruled.size() && i < 8; ++i) {
    names += StrCat(i ? ", " : "", hull.overruled[i].image, " (", Fixed(100 * hull.overruled[i].share, 1), "%)");
  }
  if (hull.overruled.size() > 8) names += StrCat(" and ", hull.overruled.size() - 8, " more");
  std::fprintf(stderr,
               "%s: warning: %zu masks cut away parts of the object the other photos see (share of the "
               "visual hull only that mask would carve): %s; the proxy keeps those parts, but each of these "
               "photos' own mask still limits where it blends\n",
               command.c_str(), hull.overruled.size(), names.c_str());
}

std::vector<Eigen::Vector3d> Positions(const ColmapModel& model, const std::vector<uint64_t>& ids) {
  std::vector<Eigen::Vector3d> xyz;
  xyz.reserve(ids.size());
  for (const uint64_t id : ids) xyz.push_back(model.points3D.at(id).xyz);
  return xyz;
}

// The floor the object stands on, if the points outside the masks show one; its points
// then leave `off_object_ids`, the points that may stand in front of the object
// (HullOcclusion): they hide only what is below the floor.
std::optional<FloorPlane> TakeOutTheFloor(const ColmapModel& model, const std::vector<uint64_t>& object_ids,
                                          std::vector<uint64_t>& off_object_ids, std::string* note) {
  std::vector<Eigen::Vector3d> cameras;
  for (const auto& [id, image] : model.images) cameras.push_back(CameraCenter(image.CamFromWorld()));
  const std::vector<Eigen::Vector3d> off_object = Positions(model, off_object_ids);
  const std::optional<FloorPlane> floor = FindFloor(Positions(model, object_ids), off_object, cameras);
  if (!floor) return floor;
  std::vector<uint64_t> occluders;
  for (size_t i = 0; i < off_object.size(); ++i) {
    if (!floor->Holds(off_object[i])) occluders.push_back(off_object_ids[i]);
  }
  *note += StrCat("; ", floor->inliers, " of the ", off_object.size(),
                  " points outside the masks on a floor under the object (the hull stops there)");
  off_object_ids = std::move(occluders);
  return floor;
}

// What the hull says of a place: inside its voxels, or outside by more than one voxel
// (its outline wobbles by about that much); between, nothing.
SpaceTest HullRegion(const VisualHull& hull) {
  return [&hull](const std::vector<Eigen::Vector3d>& points) {
    std::vector<SpaceEvidence> out(points.size(), SpaceEvidence::kUnknown);
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3i v = hull.grid.CellOf(points[i]);
      if (hull.grid.Occupied(v.x(), v.y(), v.z())) {
        out[i] = SpaceEvidence::kInside;
      } else if (!hull.grid.Near(points[i], 1)) {
        out[i] = SpaceEvidence::kOutside;
      }
    }
    return out;
  };
}

// Oriented samples of a surface, about `spacing` apart (at least one a face; more on
// large faces, on a grid of barycentric steps), each with its face's normal.
TriangleMesh SamplesOfSurface(const TriangleMesh& mesh, double spacing) {
  TriangleMesh out;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);
    const double area = 0.5 * area_normal.norm();
    if (!(area > 0.0)) continue;
    const Eigen::Vector3d normal = area_normal.normalized();
    // n steps along two sides give n(n+1)/2 samples: about one per spacing^2 of area.
    const int n = std::clamp(static_cast<int>(std::ceil(std::sqrt(2.0 * area) / spacing)), 1, 64);
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const double u = (i + 1.0 / 3.0) / n, v = (j + 1.0 / 3.0) / n;
        out.vertices.push_back(a + u * (b - a) + v * (c - a));
        out.normals.push_back(normal);
        out.colors.push_back({128, 128, 128});
      }
  }
  return out;
}

// The surface where the rays' free space ends: the measured points with their rays, the
// hull's fill samples (the rest of `cloud`) without rays, and the hull as the region.
// Points the hull dropped stay out.
PointProxy CutProxy(const ColmapModel& model, const std::vector<uint64_t>& ids, const TriangleMesh& cloud,
                    const VisualHull* hull) {
  VisibilityCutInputs cut_in;
  std::set<std::array<double, 3>> measured;
  for (SeenPoint& p : SeenPoints(model, ids)) {
    if (hull != nullptr && !hull->grid.Near(p.xyz, 1)) continue;
    measured.insert({p.xyz.x(), p.xyz.y(), p.xyz.z()});
    cut_in.points.push_back(std::move(p));
  }
  for (const Eigen::Vector3d& v : cloud.vertices) {
    if (!measured.count({v.x(), v.y(), v.z()})) cut_in.unseen_points.push_back(v);
  }
  if (hull != nullptr) cut_in.region = HullRegion(*hull);
  const VisibilityCut cut = CutByVisibility(cut_in);
  PointProxy out;
  out.mesh = cut.mesh;
  out.ran = true;
  const TopologyReport topology = CleanTopology(out.mesh);
  out.mesh.normals = VertexNormals(out.mesh);
  out.route = StrCat(cut.Describe(), " over ", cut_in.points.size(), " points and ", cut_in.unseen_points.size(),
                     " hull samples", hull != nullptr ? " within the hull" : "", "; ", topology.Describe());
  return out;
}

}  // namespace

PointProxy MeshProxyFromPoints(const ColmapInstallation& colmap, const PointProxyInputs& in) {
  if (in.model == nullptr) throw Error("MeshProxyFromPoints: no model");
  const ColmapModel& model = *in.model;
  const fs::path& masks = in.masks;
  const bool dense = in.dense.has_value();
  const std::string threads = std::to_string(in.threads);
  std::string selection;
  TriangleMesh sparse_cloud;  // the measured points (sparse or dense), for meshing and coverage
  std::vector<uint64_t> ids;  // the sparse points among them (dense points have no tracks)
  std::vector<uint64_t> outside_masks;  // the reliable points not on the object that may hide it (a stand, the room)
  std::optional<FloorPlane> floor;      // the plane the object stands on, where the points show one
  if (dense) {
    sparse_cloud = *in.dense;
    selection = StrCat("dense stereo: ", sparse_cloud.vertices.size(), " fused points");
  } else {
    ids = ReliablePoints(model, in.max_error_px);
    selection = StrCat("sparse: ", ids.size(), " reliable points");
    if (!masks.empty()) {
      const std::vector<uint64_t> reliable = std::move(ids);
      ids = PointsInsideMasks(model, reliable, masks);
      std::set_difference(reliable.begin(), reliable.end(), ids.begin(), ids.end(), std::back_inserter(outside_masks));
      selection += StrCat(", ", ids.size(), " inside the masks");
      floor = TakeOutTheFloor(model, ids, outside_masks, &selection);
    }
    sparse_cloud = OrientedPoints(model, ids);
  }
  if ((masks.empty() || dense) && !CropToWhereCamerasLook(model, sparse_cloud, &selection)) {
    selection += "; all kept (the cameras do not converge on one place)";
  }
  if (sparse_cloud.vertices.size() < 100) {
    throw Error(StrCat(in.command, ": only ", sparse_cloud.vertices.size(),
                       " reliable points: too few for a proxy mesh; pass --mesh"));
  }
  TriangleMesh cloud = sparse_cloud;
  std::optional<VisualHull> hull;
  MaskOffsets offsets;
  HullVoting voting;  // its defaults: measured in docs/benchmarks.md ("Masks as evidence")
  // Estimated masks err where their offsets do not show it (a dot of the wall taken in,
  // a handle cut by a highlight), so they never earn the tighter share that agreeing
  // masks get (it costs them held-out PSNR: docs/benchmarks.md).
  if (in.masks_estimated) voting.agreeing_share = voting.min_veto_share;
  if (!masks.empty()) {
    hull = AddVisualHull(model, ids, outside_masks, floor ? &*floor : nullptr, masks, std::stoi(threads), cloud,
                         &selection, voting, offsets);
    WarnOfOverruledMasks(*hull, in.command);
  }
  if (!dense && in.surface == ProxySurface::kVisibility) {
    PointProxy out = CutProxy(model, ids, cloud, hull ? &*hull : nullptr);
    out.route = StrCat("points (", selection, ") + ", out.route);
    return out;
  }
  std::optional<PointProxy> alternative;
  if (!dense && in.surface == ProxySurface::kAuto) alternative = CutProxy(model, ids, cloud, hull ? &*hull : nullptr);
  if (!dense && in.surface == ProxySurface::kVisibilityPoisson && hull) {
    // Where neither the points nor the hull's fill say anything (no sample within two
    // voxels), the cut's surface does: Poisson then closes those openings where free
    // space ends instead of bridging them as it likes.
    const PointProxy cut = CutProxy(model, ids, cloud, &*hull);
    VoxelGrid held = hull->grid;
    std::fill(held.occupied.begin(), held.occupied.end(), 0);
    for (const Eigen::Vector3d& v : cloud.vertices) {
      const Eigen::Vector3i c = held.CellOf(v);
      if (held.Contains(c.x(), c.y(), c.z())) held.occupied[held.Index(c.x(), c.y(), c.z())] = 1;
    }
    const TriangleMesh samples = SamplesOfSurface(cut.mesh, hull->grid.cell_size);
    size_t added = 0;
    for (size_t i = 0; i < samples.vertices.size(); ++i) {
      if (held.Near(samples.vertices[i], 2)) continue;
      AppendVertex(samples, i, cloud);
      ++added;
    }
    selection += StrCat("; ", cut.route, ": ", added, " samples of it where nothing else is");
  } else if (!dense && in.surface == ProxySurface::kVisibilityPoisson) {
    selection += "; visibility-poisson needs masks (the hull's voxels say where nothing else is): Poisson alone";
  }
  // With masks, faces must lie inside every silhouette, to 1.5 voxels: the Poisson
  // surface wanders about half a percent of the radius around the true one, so a
  // tighter clip cuts those faces out and punches holes (held-out PSNR against the
  // clip's width: docs/benchmarks.md).
  InsideTest inside;
  if (hull) {
    inside = [&, tolerance = 1.5 * hull->grid.cell_size](const TriangleMesh& centroids) {
      const std::vector<double> distance =
          SilhouetteDistance(centroids.vertices, model, masks, std::stoi(threads), hull->voting, offsets);
      std::vector<bool> flags(distance.size());
      for (size_t i = 0; i < distance.size(); ++i) {
        flags[i] = std::isfinite(distance[i]) && distance[i] >= -tolerance &&
                   (!floor || floor->Height(centroids.vertices[i]) >= -0.5 * hull->grid.cell_size);
      }
      return flags;
    };
  }
  PoissonProxy poisson = MeshWithPoisson(colmap, cloud, sparse_cloud, inside, in.workspace, threads, in.reuse);
  PointProxy out;
  out.ran = poisson.ran;
  out.mesh = std::move(poisson.mesh);
  out.route = StrCat("points (", selection, ") + ", poisson.route);
  if (!dense) {
    // The space the photos see through: faces that hide measured points from photos
    // that saw past them (the rule that drops hull samples). The lid Poisson lays over
    // a bowl's opening survives the silhouettes' clip near the rim; a shell's rim is
    // cut back through it before the inner wall joins there.
    CentroidTest free_space;
    if (hull) {
      free_space = [&, margin = kHullSlackVoxels * hull->grid.cell_size](const TriangleMesh& centroids) {
        return HidesSeenPoints(centroids, model, ids, margin);
      };
    }
    out.route += "; " + AddInnerWalls(out.mesh, SeenPoints(model, ids), free_space).Describe();
  }
  if (alternative) {
    out.cut = std::move(alternative->mesh);
    out.cut_route = StrCat("points (", selection, ") + ", alternative->route);
  }
  return out;
}

}  // namespace ulr
