#include "pipeline/colmap/known_pose_points.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "io/colmap/colmap_database.h"
#include "io/colmap/colmap_model.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "pipeline/colmap/feature_budget.h"
#include "pipeline/colmap/pair_matching.h"
#include "pipeline/progress.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// Views that share a pinhole camera share one feature_extractor call (and camera id).
std::string CameraKey(const PinholeCamera& c) { return StrCat(c.width, "x", c.height, ":", c.fx, ",", c.fy, ",", c.cx, ",", c.cy); }

void ExtractFeatures(const ColmapInstallation& colmap, const std::vector<BundleView>& views, const fs::path& images,
                     const fs::path& database, const fs::path& workspace, const std::string& threads) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(database.string() + suffix);
  std::map<std::string, std::vector<const BundleView*>> groups;
  for (const BundleView& v : views) groups[CameraKey(v.camera)].push_back(&v);
  const fs::path log = workspace / "feature_extractor.log";
  fs::remove(log);
  int group_index = 0;
  for (const auto& [key, members] : groups) {
    std::string list;
    for (const BundleView* v : members) list += v->image.filename().string() + "\n";
    const fs::path list_file = workspace / StrCat("camera_", ++group_index, "_views.txt");
    WriteFileAtomically(list_file, list);
    const PinholeCamera& c = members.front()->camera;
    std::vector<std::string> args = {"--database_path", database.string(), "--image_path", images.string(),
                                     "--image_list_path", list_file.string(), "--ImageReader.camera_model", "PINHOLE",
                                     "--ImageReader.single_camera", "1", "--ImageReader.camera_params",
                                     StrCat(c.fx, ",", c.fy, ",", c.cx, ",", c.cy), "--SiftExtraction.use_gpu", "0",
                                     "--SiftExtraction.num_threads", threads};
    const std::vector<std::string> sift = FeatureBudgetFor(std::max(c.width, c.height), 0).ColmapArgs();
    args.insert(args.end(), sift.begin(), sift.end());
    LogProgress progress = FeatureExtractionProgress(members.size());
    progress.stage = "triangulation: features";
    RunColmap(colmap, "feature_extractor", args, log, &progress);
  }
}

// Pairs whose optical axes are within `max_angle_deg`: cameras round an object that look
// more than that apart see different sides of it.
std::vector<std::pair<std::string, std::string>> OverlappingPairs(const std::vector<BundleView>& views,
                                                                  double max_angle_deg) {
  const double min_cos = std::cos(max_angle_deg * M_PI / 180.0);
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t i = 0; i < views.size(); ++i) {
    const Eigen::Vector3d a = views[i].cam_from_local.rotation.row(2).transpose();
    for (size_t j = i + 1; j < views.size(); ++j) {
      const Eigen::Vector3d b = views[j].cam_from_local.rotation.row(2).transpose();
      if (a.dot(b) >= min_cos) pairs.push_back({views[i].image.filename().string(), views[j].image.filename().string()});
    }
  }
  return pairs;
}

// The imported cameras as a COLMAP model with the database's ids, and no points.
void WriteKnownPoseModel(const std::vector<BundleView>& views, const fs::path& database, const fs::path& dir) {
  const std::map<std::string, ColmapDatabaseImage> ids = ReadColmapDatabaseImages(database);
  ColmapModel model;
  for (const BundleView& v : views) {
    const auto id = ids.find(v.image.filename().string());
    if (id == ids.end()) ThrowIn(database, StrCat("feature_extractor left out ", v.image.filename().string()));
    model.cameras[id->second.camera_id] = {id->second.camera_id, AsPinholeIntrinsics(v.camera)};
    ColmapImage image;
    image.image_id = id->second.image_id;
    image.camera_id = id->second.camera_id;
    image.name = id->first;
    image.SetCamFromWorld(v.cam_from_local);
    model.images[image.image_id] = image;
  }
  fs::create_directories(dir);
  WriteColmapText(model, dir);
}

}  // namespace

std::string DescribeTriangulation(const ColmapModel& model) {
  return StrCat(model.points3D.size(), " points in ", model.images.size(), " views");
}

ColmapModel TriangulateWithKnownPoses(const ColmapInstallation& colmap, const std::vector<BundleView>& views,
                                      const fs::path& bundle_dir, const fs::path& workspace,
                                      const KnownPoseOptions& options) {
  const fs::path images = bundle_dir / "images";
  const fs::path database = workspace / "database.db";
  fs::create_directories(workspace);
  ExtractFeatures(colmap, views, images, database, workspace, std::to_string(options.threads));
  const std::vector<std::pair<std::string, std::string>> pairs = OverlappingPairs(views, options.max_pair_angle_deg);
  if (pairs.empty()) throw Error("triangulation: no two cameras look the same way (no pair to match)");
  const fs::path log = workspace / "matches_importer.log";
  fs::remove(log);
  MatchListedPairs(colmap, pairs,
                   {"--database_path", database.string(), "--match_type", "pairs", "--SiftMatching.use_gpu", "0",
                    "--SiftMatching.num_threads", std::to_string(options.threads)},
                   workspace, log, "triangulation: matching overlapping pairs");
  const fs::path known = workspace / "known_poses";
  const fs::path triangulated = workspace / "triangulated";
  fs::remove_all(known);
  fs::remove_all(triangulated);
  WriteKnownPoseModel(views, database, known);
  fs::create_directories(triangulated);
  LogProgress progress = MappingProgress(views.size());
  progress.stage = "triangulation: points";
  RunColmap(colmap, "point_triangulator",
            {"--database_path", database.string(), "--image_path", images.string(), "--input_path", known.string(),
             "--output_path", triangulated.string(), "--Mapper.num_threads", std::to_string(options.threads),
             "--Mapper.ba_refine_focal_length", "0", "--Mapper.ba_refine_principal_point", "0",
             "--Mapper.ba_refine_extra_params", "0"},
            workspace / "point_triangulator.log", &progress);
  return ReadColmapModel(triangulated);
}

}  // namespace ulr
