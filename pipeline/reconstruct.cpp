#include "pipeline/reconstruct.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "io/atomic_directory.h"
#include "io/colmap_model.h"
#include "io/error.h"
#include "io/ply.h"
#include "pipeline/colmap_cli.h"
#include "pipeline/import_colmap.h"
#include "pipeline/progress.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxExhaustivePhotos = 250;

std::vector<std::string> ListPhotos(const fs::path& folder) {
  static const std::set<std::string> kExtensions = {".jpg", ".jpeg", ".png", ".tif", ".tiff", ".bmp"};
  std::vector<std::string> photos;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() && kExtensions.count(ext)) photos.push_back(entry.path().filename().string());
  }
  std::sort(photos.begin(), photos.end());
  return photos;
}

// A stage runs unless its stamp holds exactly this description of its inputs.
class Stage {
 public:
  Stage(const fs::path& workspace, std::string name, std::string inputs, std::vector<StageTime>& times)
      : stamp_(workspace / (name + ".done")), name_(std::move(name)), inputs_(std::move(inputs)),
        times_(times), start_(std::chrono::steady_clock::now()) {}
  bool Done() const {
    std::ifstream in(stamp_);
    if (!in) return false;
    const std::string previous((std::istreambuf_iterator<char>(in)), {});
    return previous == inputs_;
  }
  void Invalidate() const { fs::remove(stamp_); }
  void Finish(bool reused) {
    if (!reused) std::ofstream(stamp_) << inputs_;
    times_.push_back({name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(),
                      reused});
    std::fprintf(stderr, "reconstruct: %s %s in %.1f s\n", name_.c_str(), reused ? "reused" : "done",
                 times_.back().seconds);
  }

 private:
  fs::path stamp_;
  std::string name_, inputs_;
  std::vector<StageTime>& times_;
  std::chrono::steady_clock::time_point start_;
};

std::string Join(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += a + "\n";
  return s;
}

// The model with the most registered images among mapper's outputs.
ColmapModel LargestModel(const fs::path& sparse) {
  ColmapModel best;
  if (!fs::exists(sparse)) return best;
  for (const auto& entry : fs::directory_iterator(sparse)) {
    if (!entry.is_directory() || !fs::exists(entry.path() / "images.bin")) continue;
    ColmapModel model = ReadColmapModel(entry.path());
    if (model.images.size() > best.images.size()) best = std::move(model);
  }
  return best;
}

// Sparse points fit to be a surface sample, with normals pointing at their cameras.
TriangleMesh OrientedSparsePoints(const ColmapModel& model) {
  TriangleMesh cloud;
  for (const auto& [id, point] : model.points3D) {
    if (point.track.size() < 3 || !(point.error < 2.0)) continue;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (const ColmapTrackElement& t : point.track) {
      const auto image = model.images.find(t.image_id);
      if (image == model.images.end()) continue;
      normal += (CameraCenter(image->second.CamFromWorld()) - point.xyz).normalized();
    }
    if (normal.norm() < 1e-9) continue;
    cloud.vertices.push_back(point.xyz);
    cloud.normals.push_back(normal.normalized());
    cloud.colors.push_back(point.rgb);  // PoissonRecon's reader wants colours too
  }
  return cloud;
}

// Share of the sparse points that have a mesh vertex within `tolerance`: a trimmed
// Poisson mesh full of holes leaves many points uncovered.
double PointCoverage(const TriangleMesh& cloud, const TriangleMesh& mesh, double tolerance) {
  if (mesh.vertices.empty()) return 0.0;
  size_t covered = 0;
  const double tolerance2 = tolerance * tolerance;
  for (const Eigen::Vector3d& p : cloud.vertices) {
    for (const Eigen::Vector3d& v : mesh.vertices) {
      if ((v - p).squaredNorm() < tolerance2) {
        ++covered;
        break;
      }
    }
  }
  return static_cast<double>(covered) / static_cast<double>(cloud.vertices.size());
}

}  // namespace

void ReconstructOptions::Check() const {
  if (photos.empty() || output.empty()) throw Error("reconstruct: a photo folder and an output are required");
  if (!fs::is_directory(photos)) ThrowIn(photos, "not a folder of photos");
  if (!masks.empty() && !fs::is_directory(masks)) ThrowIn(masks, "not a mask folder");
  if (holdout_every < 0 || holdout_every == 1) throw Error("--holdout-every: 0 or at least 2");
  if (threads < 0) throw Error("--threads: must be >= 0");
}

ReconstructSummary RunReconstruct(const ReconstructOptions& options) {
  options.Check();
  const std::vector<std::string> photos = ListPhotos(options.photos);
  if (photos.size() < 3) {
    ThrowIn(options.photos, StrCat("found ", photos.size(), " photos; a reconstruction needs at least 3 "
                                   "(jpg, png, tif)"));
  }
  const ColmapInstallation colmap = FindColmap();
  // Refuse an existing output before minutes of work, not after.
  { AtomicDirectory probe(options.output, {options.force, {kBundleFileName}}); }
  fs::path workspace = options.workspace;
  if (workspace.empty()) workspace = fs::absolute(options.output).lexically_normal().string() + ".workspace";
  fs::create_directories(workspace);
  const std::string threads = std::to_string(options.threads > 0 ? options.threads
                                                                 : std::max(1u, std::thread::hardware_concurrency()));
  const fs::path database = workspace / "database.db";
  ReconstructSummary summary;
  summary.photos = static_cast<int>(photos.size());
  summary.colmap_version = colmap.version;

  // Features.
  std::vector<std::string> feature_args = {
      "--database_path", database.string(), "--image_path", fs::absolute(options.photos).string(),
      "--ImageReader.camera_model", options.camera_model, "--ImageReader.single_camera", "1",
      "--SiftExtraction.use_gpu", "0", "--SiftExtraction.num_threads", threads,
      // Small or low-contrast photos give few features at COLMAP's default threshold.
      "--SiftExtraction.peak_threshold", "0.002"};
  if (!options.masks.empty()) {
    feature_args.insert(feature_args.end(), {"--ImageReader.mask_path", fs::absolute(options.masks).string()});
  }
  Stage features(workspace, "features", Join(feature_args) + Join(photos), summary.stages);
  const bool features_done = features.Done() && fs::exists(database);
  if (!features_done) {
    for (const char* stale : {"matching.done", "mapping.done", "proxy.done"}) fs::remove(workspace / stale);
    fs::remove(database);
    RunColmap(colmap, "feature_extractor", feature_args, workspace / "feature_extractor.log");
  }
  features.Finish(features_done);

  // Matching.
  if (photos.size() > kMaxExhaustivePhotos) {
    throw Error(StrCat("reconstruct: ", photos.size(), " photos; matching more than ", kMaxExhaustivePhotos,
                       " is not supported yet (exhaustive matching only)"));
  }
  const std::vector<std::string> match_args = {"--database_path", database.string(),
                                               "--SiftMatching.use_gpu", "0",
                                               "--SiftMatching.guided_matching", "1",
                                               "--SiftMatching.num_threads", threads};
  Stage matching(workspace, "matching", Join(match_args), summary.stages);
  const bool matching_done = matching.Done();
  if (!matching_done) {
    fs::remove(workspace / "mapping.done");
    RunColmap(colmap, "exhaustive_matcher", match_args, workspace / "exhaustive_matcher.log");
  }
  matching.Finish(matching_done);

  // Mapping, with a relaxed retry.
  const fs::path sparse = workspace / "sparse";
  const fs::path relaxed = workspace / "sparse_relaxed";
  Stage mapping(workspace, "mapping", "mapper v1\n", summary.stages);
  const bool mapping_done = mapping.Done();
  if (!mapping_done) {
    fs::remove(workspace / "proxy.done");
    const auto map = [&](const fs::path& out, std::vector<std::string> extra, const char* log) {
      fs::remove_all(out);
      fs::create_directories(out);
      std::vector<std::string> args = {"--database_path", database.string(), "--image_path",
                                       fs::absolute(options.photos).string(), "--output_path", out.string(),
                                       "--Mapper.num_threads", threads};
      args.insert(args.end(), extra.begin(), extra.end());
      try {
        RunColmap(colmap, "mapper", args, workspace / log);
      } catch (const Error& e) {
        std::fprintf(stderr, "reconstruct: %s\n", e.what());  // a relaxed retry may still succeed
      }
    };
    map(sparse, {}, "mapper.log");
    if (LargestModel(sparse).images.size() * 100 < photos.size() * 95) {
      std::fprintf(stderr, "reconstruct: mapper registered %zu of %zu photos; retrying with relaxed "
                           "initial-pair settings\n", LargestModel(sparse).images.size(), photos.size());
      map(relaxed, {"--Mapper.init_min_tri_angle", "8", "--Mapper.init_min_num_inliers", "50",
                    "--Mapper.abs_pose_min_num_inliers", "15", "--Mapper.abs_pose_min_inlier_ratio", "0.15"},
          "mapper_relaxed.log");
    }
  }
  ColmapModel model = LargestModel(sparse);
  if (ColmapModel retry = LargestModel(relaxed); retry.images.size() > model.images.size()) model = std::move(retry);
  mapping.Finish(mapping_done);
  if (model.images.empty()) {
    throw Error(StrCat("reconstruct: COLMAP registered none of the ", photos.size(), " photos (logs in ",
                       workspace.string(), "); try more overlap between photos, more texture, or masks"));
  }
  summary.registered = static_cast<int>(model.images.size());
  std::set<std::string> registered;
  for (const auto& [id, image] : model.images) registered.insert(image.name);
  for (const std::string& p : photos) {
    if (!registered.count(p)) summary.unregistered.push_back(p);
  }
  if (summary.registered * 2 < summary.photos) {
    throw Error(StrCat("reconstruct: COLMAP registered only ", summary.registered, " of ", summary.photos,
                       " photos; left out: ", summary.unregistered.front(), " and ",
                       summary.unregistered.size() - 1, " more (logs in ", workspace.string(),
                       "); try more overlap, masks, or fewer reflective views"));
  }

  // Proxy mesh.
  Stage proxy(workspace, "proxy", options.mesh.empty() ? "poisson v1\n" : "mesh " + options.mesh.string(),
              summary.stages);
  TriangleMesh mesh;
  bool proxy_reused = options.mesh.empty();  // until poisson_mesher has to run
  if (!options.mesh.empty()) {
    mesh = ReadPly(options.mesh);
    summary.proxy_route = "--mesh " + options.mesh.string();
  } else {
    const fs::path points = workspace / "proxy_points.ply";
    const TriangleMesh cloud = OrientedSparsePoints(model);
    if (cloud.vertices.size() < 100) {
      throw Error(StrCat("reconstruct: only ", cloud.vertices.size(),
                         " reliable sparse points: too few for a proxy mesh; pass --mesh"));
    }
    WritePly(points, cloud, PlyFormat::kBinaryFloatPoints);
    for (const char* trim : {"5", "3", "0"}) {
      const fs::path mesh_file = workspace / StrCat("proxy_mesh_trim", trim, ".ply");
      if (!fs::exists(mesh_file) || !proxy.Done()) {
        proxy_reused = false;
        RunColmap(colmap, "poisson_mesher",
                  {"--input_path", points.string(), "--output_path", mesh_file.string(),
                   "--PoissonMeshing.depth", "8", "--PoissonMeshing.trim", trim,
                   "--PoissonMeshing.num_threads", threads},
                  workspace / "poisson_mesher.log");
      }
      if (!fs::exists(mesh_file)) {
        // poisson_mesher can fail with exit status 0: its log says why.
        throw Error(StrCat("reconstruct: poisson_mesher wrote no mesh; see ", (workspace / "poisson_mesher.log").string()));
      }
      mesh = ReadPly(mesh_file);
      // Too high a trim empties or fragments the mesh (holes render as nothing): keep
      // the first trim whose mesh still covers 90% of the points, else the untrimmed one.
      const Aabb box = BoundingBox(cloud);
      const double coverage = PointCoverage(cloud, mesh, 0.025 * (box.max - box.min).norm());
      summary.proxy_route = StrCat("sparse points (", cloud.vertices.size(), ") + poisson_mesher (depth 8, trim ",
                                   trim, "; covers ", static_cast<int>(100 * coverage), "% of the points)");
      if (coverage >= 0.9 && !mesh.faces.empty()) break;
    }
    if (mesh.faces.empty()) throw Error("reconstruct: poisson_mesher produced no surface; pass --mesh");
  }
  proxy.Finish(proxy_reused);

  // Bundle.
  Stage bundle_stage(workspace, "bundle", "", summary.stages);
  Provenance provenance;
  provenance.command = "ulr reconstruct";
  provenance.ulr_version = ULR_VERSION;
  provenance.inputs = {options.photos.string()};
  provenance.versions = {{"colmap", colmap.version + (colmap.cuda ? " (CUDA)" : " (no CUDA)")}};
  provenance.options_json = nlohmann::json{{"camera_model", options.camera_model},
                                           {"matcher", "exhaustive, guided"},
                                           {"proxy", summary.proxy_route},
                                           {"registered", summary.registered},
                                           {"photos", summary.photos},
                                           {"holdout_every", options.holdout_every}}
                                .dump();
  AtomicDirectory out(options.output, {options.force, {kBundleFileName}});
  WriteBundleFromColmap({&model, options.photos, options.masks, mesh, options.holdout_every, 0}, out.staging(),
                        provenance);
  out.Commit();
  bundle_stage.Finish(false);
  summary.output = out.destination();
  return summary;
}

}  // namespace ulr
