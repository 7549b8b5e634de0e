#include "pipeline/proxy/proxy_points.h"

#include <algorithm>
#include <map>

#include <Eigen/Eigenvalues>

#include "io/core/error.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "pipeline/colmap/poisson_proxy.h"
#include "pipeline/proxy/visual_hull.h"

namespace ulr {
namespace fs = std::filesystem;

// Sparse points fit to be a surface sample: seen in 3 photos, within 2 px.
std::vector<uint64_t> ReliablePoints(const ColmapModel& model, double max_error_px) {
  std::vector<uint64_t> ids;
  for (const auto& [id, point] : model.points3D) {
    if (point.track.size() >= 3 && point.error < max_error_px) ids.push_back(id);
  }
  return ids;
}

// Keeps the points that fall inside the object mask in most of the photos that see
// them (one mask in memory at a time: masks of 300 large photos would not fit).
std::vector<uint64_t> PointsInsideMasks(const ColmapModel& model, const std::vector<uint64_t>& ids,
                                        const fs::path& masks) {
  std::map<uint64_t, std::pair<int, int>> votes;  // id -> (inside, seen)
  for (const uint64_t id : ids) votes[id] = {0, 0};
  for (const auto& [image_id, image] : model.images) {
    const fs::path file = RequireMask(masks, image.name);
    const Image mask = ReadMask(file);
    for (const ColmapPoint2D& p : image.points2D) {
      const auto vote = votes.find(p.point3D_id);
      if (vote == votes.end()) continue;
      const int x = std::clamp(static_cast<int>(p.xy.x()), 0, mask.width - 1);
      const int y = std::clamp(static_cast<int>(p.xy.y()), 0, mask.height - 1);
      vote->second.first += mask.at(x, y, 0) > 0.5f;
      vote->second.second += 1;
    }
  }
  std::vector<uint64_t> kept;
  for (const auto& [id, v] : votes) {
    if (2 * v.first > v.second) kept.push_back(id);
  }
  return kept;
}

// The point nearest to all optical axes in the least-squares sense: sum over cameras of
// (I - a a^T) (x - c) = 0.
std::optional<LookedAtBall> WhereCamerasLook(const ColmapModel& model) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> centers;
  for (const auto& [id, image] : model.images) {
    const Rigid3 cam = image.CamFromWorld();
    const Eigen::Vector3d c = CameraCenter(cam);
    const Eigen::Vector3d axis = cam.rotation.row(2).transpose();
    const Eigen::Matrix3d off_axis = Eigen::Matrix3d::Identity() - axis * axis.transpose();
    a += off_axis;
    b += off_axis * c;
    centers.push_back(c);
  }
  if (centers.empty()) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(a);
  if (!(eigen.eigenvalues()(0) > 0.05 * static_cast<double>(centers.size()))) return std::nullopt;
  LookedAtBall ball;
  ball.center = a.ldlt().solve(b);
  std::vector<double> distances;
  for (const Eigen::Vector3d& c : centers) distances.push_back((c - ball.center).norm());
  std::nth_element(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2),
                   distances.end());
  ball.radius = distances[distances.size() / 2];
  return ball;
}

std::vector<uint64_t> PointsInBall(const ColmapModel& model, const std::vector<uint64_t>& ids,
                                   const LookedAtBall& ball) {
  std::vector<uint64_t> kept;
  for (const uint64_t id : ids) {
    if ((model.points3D.at(id).xyz - ball.center).norm() <= ball.radius) kept.push_back(id);
  }
  return kept;
}

bool CropToWhereCamerasLook(const ColmapModel& model, TriangleMesh& cloud, std::string* note) {
  const std::optional<LookedAtBall> ball = WhereCamerasLook(model);
  if (!ball) return false;
  TriangleMesh kept;
  for (size_t i = 0; i < cloud.vertices.size(); ++i) {
    if ((cloud.vertices[i] - ball->center).norm() > ball->radius) continue;
    AppendVertex(cloud, i, kept);
  }
  *note += StrCat("; ", kept.vertices.size(), " of ", cloud.vertices.size(),
                  " within the median camera distance of where the cameras look");
  cloud = std::move(kept);
  return true;
}

std::vector<SeenPoint> SeenPoints(const ColmapModel& model, const std::vector<uint64_t>& ids) {
  std::vector<SeenPoint> points;
  for (const uint64_t id : ids) {
    const ColmapPoint3D& point = model.points3D.at(id);
    SeenPoint& seen = points.emplace_back(SeenPoint{point.xyz, {}, point.rgb});
    for (const ColmapTrackElement& t : point.track) {
      seen.seen_from.push_back(CameraCenter(model.images.at(t.image_id).CamFromWorld()));
    }
  }
  return points;
}

// The chosen points with normals pointing at the cameras that see them.
TriangleMesh OrientedPoints(const ColmapModel& model, const std::vector<uint64_t>& ids) {
  return OrientTowardsCameras(SeenPoints(model, ids));
}

// With masks: the visual hull fills where the sparse points leave gaps (samples of its
// outline outside the voxels that hold sparse points, and hiding none, join the cloud),
// and sparse points outside the hull (mismatches) leave it. Returns the hull, whose
// voxel size sets the clip's tolerance.
VisualHull AddVisualHull(const ColmapModel& model, const std::vector<uint64_t>& point_ids,
                         const std::vector<uint64_t>& occluder_ids, const FloorPlane* floor, const fs::path& masks,
                         int threads, TriangleMesh& cloud, std::string* note, const HullVoting& voting,
                         MaskOffsets& offsets) {
  Aabb box = BoundingBox(cloud);
  const Eigen::Vector3d margin = 0.25 * (box.max - box.min);
  box.min -= margin;
  box.max += margin;
  constexpr int kResolution = 128;
  // The voted hull's outline gives each mask's offset against the others; the hull is
  // carved again with the offsets taken out, twice (a second round moves the estimates
  // closer to the drawn offsets: docs/benchmarks.md, "Masks as evidence").
  constexpr int kOffsetRounds = 2;
  HullVoting occluded = voting;
  occluded.occlusion.gap = kHullSlackVoxels * (box.max - box.min).maxCoeff() / kResolution;
  occluded.occlusion.point_ids = occluder_ids;
  offsets = MeasureMaskOffsets(model, masks, box, kResolution, threads, occluded, kOffsetRounds);
  const HullVoting voted = WidenedForWobble(occluded, offsets);
  VisualHull carved = CarveVisualHull(model, masks, box, kResolution, threads, voted, offsets);
  if (MasksAgree(carved, offsets, voted) && voted.agreeing_share < voted.min_veto_share) {
    HullVoting tighter = voted;
    tighter.min_veto_share = voted.agreeing_share;
    carved = CarveVisualHull(model, masks, box, kResolution, threads, tighter, offsets);
    carved.rule += " (the masks agree: the tighter share)";
  }
  // Below the floor is not the object (it stands on the floor, the cameras above), yet
  // no silhouette carves the space under its base that the photos see it over. The
  // plane itself, not its tolerance: the object's base is on it.
  size_t below_floor = 0;
  if (floor != nullptr) {
    VoxelGrid& grid = carved.grid;
    for (int z = 0; z < grid.size.z(); ++z)
      for (int y = 0; y < grid.size.y(); ++y)
        for (int x = 0; x < grid.size.x(); ++x) {
          const size_t i = grid.Index(x, y, z);
          if (grid.occupied[i] && floor->Height(grid.Center(x, y, z)) < 0) {
            grid.occupied[i] = 0;
            ++below_floor;
          }
        }
  }
  const VoxelGrid& hull = carved.grid;
  VoxelGrid sparse = hull;  // same lattice, marking voxels with sparse points
  std::fill(sparse.occupied.begin(), sparse.occupied.end(), 0);
  TriangleMesh kept;
  for (size_t i = 0; i < cloud.vertices.size(); ++i) {
    if (!hull.Near(cloud.vertices[i], 1)) continue;
    AppendVertex(cloud, i, kept);
    const Eigen::Vector3i v = hull.CellOf(cloud.vertices[i]);
    if (hull.Contains(v.x(), v.y(), v.z())) sparse.occupied[sparse.Index(v.x(), v.y(), v.z())] = 1;
  }
  const size_t outside = cloud.vertices.size() - kept.vertices.size();
  const TriangleMesh outline = SilhouetteSurfaceSamples(hull, model, masks, threads, carved.voting, offsets);
  const TriangleMesh samples = SamplesNotHidingPoints(outline, model, point_ids, kHullSlackVoxels * hull.cell_size);
  const size_t opened = outline.vertices.size() - samples.vertices.size();
  size_t filled = 0;
  for (size_t i = 0; i < samples.vertices.size(); ++i) {
    // Not in a voxel that holds a sparse point: the point is the surface there. Any wider
    // exclusion leaves the outline to the sparse points, which lie up to a voxel inside
    // it: on the dense preset, excluding the 26 neighbours too cost 1.6 dB and 1.6% of the
    // held-out masks' coverage; a wider one still leaves thin parts (the jug's handle) to
    // too few points (docs/benchmarks.md, "Masks as evidence" and the proxy table).
    if (sparse.Near(samples.vertices[i], 0)) continue;
    AppendVertex(samples, i, kept);
    ++filled;
  }
  *note += StrCat("; visual hull ", hull.size.x(), "x", hull.size.y(), "x", hull.size.z(),
                  floor != nullptr ? StrCat(" (", below_floor, " voxels below the floor carved)") : std::string(), ": ", outside,
                  " points outside it dropped; of ", outline.vertices.size(), " samples of its outline, ", opened,
                  " hid points the photos see past them and ", filled, " fill the gaps; mesh clipped to it (",
                  carved.Describe(), "; ", DescribeMaskOffsets(offsets), ")");
  cloud = std::move(kept);
  return carved;
}

}  // namespace ulr
