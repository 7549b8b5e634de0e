#include "pipeline/proxy/sparse_proxy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "io/core/error.h"
#include "io/core/format.h"
#include "pipeline/progress.h"
#include "pipeline/proxy/floor_plane.h"
#include "pipeline/proxy/inner_walls.h"
#include "pipeline/proxy/proxy_points.h"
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
  HullVoting voting;  // its defaults: measured in docs/benchmarks.md ("Issue 12")
  // Estimated masks err where their offsets do not show it (a dot of the wall taken in,
  // a handle cut by a highlight), so they never earn the tighter share that agreeing
  // masks get: 2.2-2.6 dB below the truth with it, 1.6-1.9 without (docs/benchmarks.md).
  if (in.masks_estimated) voting.agreeing_share = voting.min_veto_share;
  if (!masks.empty()) {
    hull = AddVisualHull(model, ids, outside_masks, floor ? &*floor : nullptr, masks, std::stoi(threads), cloud,
                         &selection, voting, offsets);
    WarnOfOverruledMasks(*hull, in.command);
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
  return out;
}

}  // namespace ulr
