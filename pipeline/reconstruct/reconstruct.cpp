#include "pipeline/reconstruct/reconstruct.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "io/colmap/colmap_model.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "pipeline/colmap/camera_model_selection.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/colmap/dense_stereo.h"
#include "pipeline/colmap/poisson_proxy.h"
#include "pipeline/colmap/workspace.h"
#include "pipeline/import/photo_bundle.h"
#include "pipeline/progress.h"
#include "pipeline/reconstruct/photo_survey.h"
#include "pipeline/reconstruct/proxy_points.h"
#include "pipeline/reconstruct/visual_hull.h"
#include "pipeline/reconstruct/workspace_stage.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// Exhaustive matching costs n^2/2 pairs (their cost per pair: docs/benchmarks.md);
// above this a vocabulary tree built from the photos themselves picks the pairs worth
// matching.
constexpr size_t kMaxExhaustivePhotos = 120;
constexpr int kVocabTreeNeighbours = 30;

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

}  // namespace

void ReconstructOptions::Check() const {
  if (photos.empty() || output.empty()) throw Error("reconstruct: a photo folder and an output are required");
  if (!fs::is_directory(photos)) ThrowIn(photos, "not a folder of photos");
  if (!masks.empty() && !fs::is_directory(masks)) ThrowIn(masks, "not a mask folder");
  if (mask_features && masks.empty()) throw Error("--mask-features needs --masks");
  if (holdout_every < 0 || holdout_every == 1) throw Error("--holdout-every: 0 or at least 2");
  if (threads < 0) throw Error("--threads: must be >= 0");
  if (camera_model != "auto" && !CameraModelFromName(camera_model)) {
    throw Error(StrCat("--camera-model: '", camera_model, "' is not a COLMAP camera model (or auto)"));
  }
  if (!(max_reprojection_error > 0)) throw Error("--max-reprojection-error: must be > 0");
  if (proxy != "auto" && proxy != "sparse" && proxy != "dense") {
    throw Error(StrCat("--proxy: '", proxy, "' (choose auto, sparse or dense)"));
  }
  if (matcher != "auto" && matcher != "exhaustive" && matcher != "vocab-tree") {
    throw Error(StrCat("--matcher: '", matcher, "' (choose auto, exhaustive or vocab-tree)"));
  }
}

ReconstructSummary RunReconstruct(const ReconstructOptions& options) {
  options.Check();
  const ColmapInstallation colmap = FindColmap();
  CheckColmapVersion(colmap);
  const auto survey_start = std::chrono::steady_clock::now();
  const PhotoSurvey survey = SurveyPhotos(options.photos, options.skip_bad_photos);
  const double survey_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - survey_start).count();
  for (const std::string& w : SurveyWarnings(survey)) std::fprintf(stderr, "reconstruct: %s\n", w.c_str());
  const std::vector<std::string>& photos = survey.photos;
  if (photos.size() < 3) {
    ThrowIn(options.photos, StrCat("found ", photos.size(), " usable photos; a reconstruction needs at least 3 "
                                   "overlapping ones"));
  }
  // Refuse an existing output before minutes of work, not after.
  { AtomicDirectory probe(options.output, {options.force, {kBundleFileName}}); }
  const fs::path workspace = PrepareWorkspace(options.output, options.workspace);
  const std::string threads = std::to_string(WorkerThreads(options.threads));
  const fs::path database = workspace / "database.db";
  ReconstructSummary summary;
  summary.photos = static_cast<int>(photos.size());
  summary.colmap_version = colmap.version;
  summary.stages.push_back({"photos", survey_seconds, false});

  // Features: one COLMAP camera per group of photos from one body, focal length and size,
  // started from the EXIF focal length where there is one.
  const std::string model_name = options.camera_model == "auto" ? "SIMPLE_RADIAL" : options.camera_model;
  std::vector<std::vector<std::string>> feature_runs;
  for (size_t g = 0; g < survey.groups.size(); ++g) {
    const CameraGroup& group = survey.groups[g];
    const fs::path list = workspace / StrCat("camera_", g + 1, "_photos.txt");
    WriteFileAtomically(list, Join(group.photos));
    std::vector<std::string> args = {
        "--database_path", database.string(), "--image_path", fs::absolute(options.photos).string(),
        "--image_list_path", list.string(), "--ImageReader.camera_model", model_name,
        "--ImageReader.single_camera", "1", "--SiftExtraction.use_gpu", "0", "--SiftExtraction.num_threads",
        threads,
        // Small or low-contrast photos give few features at COLMAP's default threshold.
        "--SiftExtraction.peak_threshold", "0.002"};
    if (group.focal_length_px > 0 && model_name == "SIMPLE_RADIAL") {
      args.insert(args.end(), {"--ImageReader.camera_params",
                               StrCat(group.focal_length_px, ",", 0.5 * group.width, ",", 0.5 * group.height, ",0")});
    }
    if (options.mask_features) {
      args.insert(args.end(), {"--ImageReader.mask_path", fs::absolute(options.masks).string()});
    }
    feature_runs.push_back(std::move(args));
  }
  std::string feature_inputs;
  for (size_t g = 0; g < feature_runs.size(); ++g) feature_inputs += Join(feature_runs[g]) + Join(survey.groups[g].photos);
  const std::string tool = StrCat("colmap ", colmap.version, colmap.cuda ? " CUDA" : "", "\n");
  WorkspaceStage features(workspace, "features", tool + feature_inputs, nullptr, summary.stages);
  const bool features_done = features.Done() && fs::exists(database);
  if (!features_done) {
    fs::remove(database);  // COLMAP would add to it
    fs::remove(workspace / "feature_extractor.log");
    for (size_t g = 0; g < feature_runs.size(); ++g) {
      const LogProgress progress = FeatureExtractionProgress(survey.groups[g].photos.size());
      RunColmap(colmap, "feature_extractor", feature_runs[g], workspace / "feature_extractor.log", &progress);
    }
  }
  features.Finish(features_done);

  // Matching.
  const std::vector<std::string> sift_args = {"--database_path", database.string(), "--SiftMatching.use_gpu", "0",
                                              "--SiftMatching.guided_matching", "1",
                                              "--SiftMatching.num_threads", threads};
  const bool exhaustive = options.matcher == "exhaustive" ||
                          (options.matcher == "auto" && photos.size() <= kMaxExhaustivePhotos);
  const fs::path vocab_tree = workspace / "vocab_tree.bin";
  std::vector<std::string> match_args = sift_args;
  if (exhaustive) {
    // Small blocks: the same pairs, but progress in finer steps.
    match_args.insert(match_args.end(), {"--ExhaustiveMatching.block_size", "10"});
  } else {
    match_args.insert(match_args.end(), {"--VocabTreeMatching.vocab_tree_path", vocab_tree.string(),
                                         "--VocabTreeMatching.num_images", std::to_string(kVocabTreeNeighbours)});
  }
  summary.matcher = exhaustive ? StrCat("exhaustive (", photos.size() * (photos.size() - 1) / 2, " pairs), guided")
                               : StrCat("vocabulary tree from the photos, ", kVocabTreeNeighbours,
                                        " nearest per photo, guided");
  WorkspaceStage matching(workspace, "matching", Join(match_args), &features, summary.stages);
  const bool matching_done = matching.Done();
  if (!matching_done) {
    if (exhaustive) {
      const size_t blocks = (photos.size() + 9) / 10;
      const LogProgress progress = MatchingProgress("matching (blocks)", blocks * blocks);
      RunColmap(colmap, "exhaustive_matcher", match_args, workspace / "exhaustive_matcher.log", &progress);
    } else {
      // About 100 visual words per photo's worth of features keeps retrieval selective.
      RunColmap(colmap, "vocab_tree_builder",
                {"--database_path", database.string(), "--vocab_tree_path", vocab_tree.string(),
                 "--num_visual_words", std::to_string(std::clamp<size_t>(photos.size() * 100, 1000, 65536))},
                workspace / "vocab_tree_builder.log");
      const LogProgress progress = MatchingProgress("matching (photos)", photos.size());
      RunColmap(colmap, "vocab_tree_matcher", match_args, workspace / "vocab_tree_matcher.log", &progress);
    }
  }
  matching.Finish(matching_done);

  // Mapping, with a relaxed retry.
  const fs::path sparse = workspace / "sparse";
  const fs::path relaxed = workspace / "sparse_relaxed";
  const std::string filter = std::to_string(options.max_reprojection_error);
  WorkspaceStage mapping(workspace, "mapping", filter, &matching, summary.stages);
  const bool mapping_done = mapping.Done();
  if (!mapping_done) {
    const auto map = [&](const fs::path& out, std::vector<std::string> extra, const char* log) {
      fs::remove_all(out);
      fs::create_directories(out);
      std::vector<std::string> args = {"--database_path", database.string(), "--image_path",
                                       fs::absolute(options.photos).string(), "--output_path", out.string(),
                                       "--Mapper.num_threads", threads,
                                       // Reflections give matches that fit no single 3-D point;
                                       // COLMAP's 4 px lets them bend the poses.
                                       "--Mapper.filter_max_reproj_error", filter};
      args.insert(args.end(), extra.begin(), extra.end());
      try {
        const LogProgress progress = MappingProgress(photos.size());
        RunColmap(colmap, "mapper", args, workspace / log, &progress);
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

  if (!summary.unregistered.empty()) {
    std::string names;
    for (size_t i = 0; i < summary.unregistered.size() && i < 10; ++i) names += " " + summary.unregistered[i];
    std::fprintf(stderr, "reconstruct: %zu photos not registered:%s%s\n", summary.unregistered.size(),
                 names.c_str(), summary.unregistered.size() > 10 ? " ..." : "");
  }

  // Intrinsics: the simplest camera model the residuals ask for.
  const fs::path final_model = workspace / "sparse_final";
  WorkspaceStage intrinsics(workspace, "intrinsics", options.camera_model, &mapping, summary.stages);
  const bool intrinsics_done = intrinsics.Done() && fs::exists(final_model / "cameras.bin") &&
                               fs::exists(workspace / "camera_model.txt");
  if (intrinsics_done) {
    model = ReadColmapModel(final_model);
    std::ifstream in(workspace / "camera_model.txt");
    std::getline(in, summary.camera_model);
  } else {
    if (options.camera_model == "auto") {
      summary.camera_model = SelectCameraModel(model, colmap, workspace).Reason();
    } else {
      summary.camera_model = options.camera_model + ": as asked (--camera-model)";
    }
    fs::remove_all(final_model);
    WriteColmapBinary(model, final_model);
    WriteFileAtomically(workspace / "camera_model.txt", summary.camera_model + "\n");
  }
  if (!Progress::Quiet()) std::fprintf(stderr, "reconstruct: camera model %s\n", summary.camera_model.c_str());
  intrinsics.Finish(intrinsics_done);

  // Proxy mesh.
  const std::string proxy_inputs = options.mesh.empty()
                                       ? StrCat("poisson\n", options.masks.string(), "\n", options.proxy)
                                       : "mesh " + options.mesh.string();
  WorkspaceStage proxy(workspace, "proxy", proxy_inputs, &intrinsics, summary.stages);
  TriangleMesh mesh;
  bool proxy_reused = options.mesh.empty();  // until poisson_mesher has to run
  if (!options.mesh.empty()) {
    mesh = ReadPly(options.mesh);
    summary.proxy_route = "--mesh " + options.mesh.string();
  } else {
    const bool dense = options.proxy == "dense" || (options.proxy == "auto" && colmap.cuda);
    std::string selection;
    TriangleMesh sparse_cloud;  // the measured points (sparse or dense), for meshing and coverage
    std::vector<uint64_t> ids;  // the sparse points among them (dense points have no tracks)
    if (dense) {
      sparse_cloud = DenseStereoPoints(colmap, final_model, fs::absolute(options.photos), workspace, 2000);
      selection = StrCat("dense stereo: ", sparse_cloud.vertices.size(), " fused points");
    } else {
      ids = ReliablePoints(model);
      selection = StrCat("sparse: ", ids.size(), " reliable points");
      if (!options.masks.empty()) {
        ids = PointsInsideMasks(model, ids, options.masks);
        selection += StrCat(", ", ids.size(), " inside the masks");
      }
      sparse_cloud = OrientedPoints(model, ids);
    }
    if ((options.masks.empty() || dense) && !CropToWhereCamerasLook(model, sparse_cloud, &selection)) {
      selection += "; all kept (the cameras do not converge on one place)";
    }
    if (sparse_cloud.vertices.size() < 100) {
      throw Error(StrCat("reconstruct: only ", sparse_cloud.vertices.size(),
                         " reliable points: too few for a proxy mesh; pass --mesh"));
    }
    TriangleMesh cloud = sparse_cloud;
    std::optional<VoxelGrid> hull;
    if (!options.masks.empty()) hull = AddVisualHull(model, ids, options.masks, std::stoi(threads), cloud, &selection);
    // With masks, faces must lie inside every silhouette, to 1.5 voxels: the Poisson
    // surface wanders about half a percent of the radius around the true one, so a
    // tighter clip cuts those faces out and punches holes (held-out PSNR against the
    // clip's width: docs/benchmarks.md).
    InsideTest inside;
    if (hull) {
      inside = [&, tolerance = 1.5 * hull->cell_size](const std::vector<Eigen::Vector3d>& points) {
        const std::vector<double> distance = SilhouetteDistance(points, model, options.masks, std::stoi(threads));
        std::vector<bool> flags(points.size());
        for (size_t i = 0; i < points.size(); ++i) flags[i] = std::isfinite(distance[i]) && distance[i] >= -tolerance;
        return flags;
      };
    }
    PoissonProxy poisson = MeshWithPoisson(colmap, cloud, sparse_cloud, inside, workspace, threads, proxy.Done());
    proxy_reused = !poisson.ran;
    mesh = std::move(poisson.mesh);
    summary.proxy_route = StrCat("points (", selection, ") + ", poisson.route);
  }
  proxy.Finish(proxy_reused);

  // Bundle.
  WorkspaceStage bundle_stage(workspace, "bundle", "", &proxy, summary.stages);
  Provenance provenance;
  provenance.command = "ulr reconstruct";
  provenance.ulr_version = ULR_VERSION;
  provenance.inputs = {options.photos.string()};
  provenance.versions = {{"colmap", colmap.version + (colmap.cuda ? " (CUDA)" : " (no CUDA)")}};
  provenance.options_json = nlohmann::json{{"camera_model", summary.camera_model},
                                           {"matcher", summary.matcher},
                                           {"max_reprojection_error_px", options.max_reprojection_error},
                                           {"cameras", survey.groups.size()},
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
