#include "pipeline/colmap/track_filtering.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "io/core/error.h"
#include "io/core/format.h"
#include "pipeline/colmap/camera_model_selection.h"

namespace ulr {
namespace fs = std::filesystem;

namespace {

// The widest angle between two of the track's rays, degrees.
double WidestAngleDeg(const ColmapModel& model, const ColmapPoint3D& point) {
  std::vector<Eigen::Vector3d> rays;
  for (const ColmapTrackElement& t : point.track) {
    const Rigid3 cam_from_world = model.images.at(t.image_id).CamFromWorld();
    rays.push_back((point.xyz - CameraCenter(cam_from_world)).normalized());
  }
  double widest = 0.0;
  for (size_t i = 0; i < rays.size(); ++i)
    for (size_t j = i + 1; j < rays.size(); ++j) {
      // atan2 of |cross| and dot: exact for nearly parallel rays, where acos is not.
      widest = std::max(widest, std::atan2(rays[i].cross(rays[j]).norm(), rays[i].dot(rays[j])));
    }
  return widest * 180.0 / std::numbers::pi;
}

void Unlink(ColmapModel& model, const ColmapTrackElement& t) {
  model.images.at(t.image_id).points2D.at(t.point2D_idx).point3D_id = kInvalidPoint3DId;
}

}  // namespace

std::string TrackFilterReport::Describe() const {
  std::string s = StrCat(observations_dropped, " observations off by more than ", Fixed(threshold_px, 2), " px and ",
                         points_dropped, " points on fewer than 3 photos or narrow rays dropped (", points_kept,
                         " kept)");
  if (!adjusted) return s + ": too few left to adjust again, the model kept as mapped";
  return s + StrCat(", adjusted again: ", Fixed(rms_before_px, 4), " -> ", Fixed(rms_after_px, 4),
                    " px RMS; triangulated again with those cameras: ", points_triangulated, " points");
}

TrackFilterReport FilterTracks(ColmapModel& model, const TrackFilter& filter) {
  TrackFilterReport report;
  report.rms_before_px = ReprojectionRms(model);
  report.threshold_px = std::max(filter.min_error_px, filter.max_error_rms * report.rms_before_px);
  for (auto it = model.points3D.begin(); it != model.points3D.end();) {
    ColmapPoint3D& point = it->second;
    std::vector<ColmapTrackElement> kept;
    for (const ColmapTrackElement& t : point.track) {
      if (ObservationError(model, point, t) <= report.threshold_px) {
        kept.push_back(t);
      } else {
        Unlink(model, t);
        ++report.observations_dropped;
      }
    }
    point.track = std::move(kept);
    if (point.track.size() < filter.min_track_length || WidestAngleDeg(model, point) < filter.min_angle_deg) {
      for (const ColmapTrackElement& t : point.track) Unlink(model, t);
      ++report.points_dropped;
      it = model.points3D.erase(it);
      continue;
    }
    ++it;
  }
  report.points_kept = model.points3D.size();
  report.rms_after_px = ReprojectionRms(model);
  return report;
}

TrackFilterReport TightenTracks(ColmapModel& model, const ColmapInstallation& colmap, const fs::path& workspace,
                                const Retriangulation& triangulation, const TrackFilter& filter) {
  ColmapModel filtered = model;
  TrackFilterReport report = FilterTracks(filtered, filter);
  std::map<uint32_t, size_t> seen;
  for (const auto& [id, point] : filtered.points3D)
    for (const ColmapTrackElement& t : point.track) ++seen[t.image_id];
  bool enough = filtered.points3D.size() >= 100;
  for (const auto& [id, image] : filtered.images) enough = enough && seen[id] >= 15;
  if (!enough) {  // the mapper's model stands
    report.rms_after_px = report.rms_before_px;
    return report;
  }
  const fs::path out = workspace / "tracks_adjusted";
  const ColmapModel adjusted = AdjustBundle(filtered, colmap, workspace / "tracks_filtered", out,
                                            workspace / "bundle_adjuster_tracks.log", filter.refine_principal_point);
  report.rms_after_px = ReprojectionRms(adjusted);
  report.adjusted = true;
  const fs::path triangulated = workspace / "tracks_triangulated";
  fs::remove_all(triangulated);
  fs::create_directories(triangulated);
  std::vector<std::string> args = {"--database_path", triangulation.database.string(), "--image_path",
                                   triangulation.images.string(), "--input_path", out.string(), "--output_path",
                                   triangulated.string()};
  args.insert(args.end(), triangulation.args.begin(), triangulation.args.end());
  RunColmap(colmap, "point_triangulator", args, workspace / "point_triangulator.log");
  model = ReadColmapModel(triangulated);
  report.points_triangulated = model.points3D.size();
  return report;
}

}  // namespace ulr
