#include "pipeline/reconstruct/stages.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_database.h"
#include "io/colmap/colmap_model.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/image/image.h"
#include "io/image/mask.h"
#include "io/ply/ply.h"
#include "pipeline/colmap/camera_model_selection.h"
#include "pipeline/colmap/track_filtering.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/colmap/dense_stereo.h"
#include "pipeline/colmap/feature_budget.h"
#include "pipeline/colmap/matching_plan.h"
#include "pipeline/colmap/pair_matching.h"
#include "pipeline/colmap/poisson_proxy.h"
#include "pipeline/colmap/workspace.h"
#include "pipeline/eval/proxy_choice.h"
#include "pipeline/import/photo_bundle.h"
#include "pipeline/progress.h"
#include "pipeline/provenance.h"
#include "pipeline/proxy/inner_walls.h"
#include "pipeline/reconstruct/input_checks.h"
#include "pipeline/proxy/mask_estimate.h"
#include "pipeline/reconstruct/photo_refinement.h"
#include "pipeline/reconstruct/photo_survey.h"
#include "pipeline/proxy/proxy_points.h"
#include "pipeline/proxy/sparse_proxy.h"
#include "pipeline/proxy/visual_hull.h"
#include "pipeline/reconstruct/workspace_stage.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// Exhaustive matching costs n^2/2 pairs (their cost per pair: docs/benchmarks.md). Up
// to 25 photos (300 pairs) a first pass would cost more than it saves; up to 150 the
// first pass over every pair (about 15 ms each) stays cheap; beyond, a vocabulary tree
// picks candidates at a cost linear in the photos.
constexpr size_t kMaxExhaustivePhotos = 25;
constexpr size_t kMaxPlannedPhotos = 150;
constexpr int kVocabTreeNeighbours = 30;
// The vocabulary tree is trained (k-means, the builder's cost) on this many photos'
// descriptors; every photo is then indexed and queried.
constexpr size_t kVocabTreeTrainingPhotos = 100;
// The first pass: a few hundred of the coarsest features on a small copy of each photo
// give which pairs overlap (the plan), not the poses.
constexpr int kFirstPassFeatures = 256;
constexpr int kFirstPassWorkingSize = 640;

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

// One feature_extractor call per camera group (its own intrinsics, started from the
// EXIF focal length where there is one), SIFT at each group's budget.
struct FeatureRun {
  std::vector<std::string> base_args;  // everything but the budget
  const CameraGroup* group = nullptr;
  FeatureBudget budget;
  std::vector<std::string> Args() const {
    std::vector<std::string> args = base_args;
    const std::vector<std::string> sift = budget.ColmapArgs();
    args.insert(args.end(), sift.begin(), sift.end());
    return args;
  }
};

std::vector<FeatureRun> PlanFeatureRuns(const PhotoSurvey& survey, const ReconstructOptions& options,
                                        const fs::path& database, const fs::path& workspace, const char* prefix,
                                        const fs::path& mask_path, int working_size, int max_features,
                                        const std::string& threads) {
  const std::string model_name = options.camera_model == "auto" ? "SIMPLE_RADIAL" : options.camera_model;
  std::vector<FeatureRun> runs;
  for (size_t g = 0; g < survey.groups.size(); ++g) {
    const CameraGroup& group = survey.groups[g];
    const fs::path list = workspace / StrCat(prefix, "camera_", g + 1, "_photos.txt");
    WriteFileAtomically(list, Join(group.photos));
    FeatureRun run;
    run.group = &group;
    run.budget = FeatureBudgetFor(std::max(group.width, group.height), working_size);
    if (max_features > 0) run.budget.max_features = std::min(run.budget.max_features, max_features);
    run.base_args = {"--database_path", database.string(), "--image_path", fs::absolute(options.photos).lexically_normal().string(),
                     "--image_list_path", list.string(), "--ImageReader.camera_model", model_name,
                     "--ImageReader.single_camera", "1", "--SiftExtraction.use_gpu", "0",
                     "--SiftExtraction.num_threads", threads};
    if (group.focal_length_px > 0 && model_name == "SIMPLE_RADIAL") {
      run.base_args.insert(run.base_args.end(), {"--ImageReader.camera_params",
                                       StrCat(group.focal_length_px, ",", 0.5 * group.width, ",",
                                              0.5 * group.height, ",0")});
    }
    if (!mask_path.empty()) {
      run.base_args.insert(run.base_args.end(), {"--ImageReader.mask_path", mask_path.string()});
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

// Runs each feature_extractor call into a fresh `database`, appending to `log`.
void ExtractFeatures(const ColmapInstallation& colmap, const std::vector<FeatureRun>& runs, const fs::path& database,
                     const fs::path& log, const char* stage) {
  // COLMAP would add to an old database; SQLite would replay an old journal into a new one.
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(database.string() + suffix);
  std::map<std::string, int> cap;
  for (const FeatureRun& run : runs) {
    LogProgress progress = FeatureExtractionProgress(run.group->photos.size());
    progress.stage = stage;
    RunColmap(colmap, "feature_extractor", run.Args(), log, &progress);
    for (const std::string& name : run.group->photos) cap[name] = run.budget.max_features;
  }
  // COLMAP passes its cap by a scale level and the orientations: held here, so that the
  // budget is what the summary says and what matching pays for.
  KeepCoarsestFeatures(database, cap);
}

// Full-resolution pixels per working-size pixel (the largest over the camera groups).
// Keypoints come back in full-resolution pixels, but they are only as precise as the
// image SIFT saw: every pixel tolerance (RANSAC, the mapper's filters, which points are
// reliable) is meant in working-size pixels and scales by this.
double FullPixelsPerWorkingPixel(const std::vector<FeatureRun>& runs) {
  double scale = 1.0;
  for (const FeatureRun& run : runs) {
    scale = std::max(scale, std::max(run.group->width, run.group->height) / double(run.budget.working_size));
  }
  return scale;
}

// Lowers the peak threshold of every group whose median photo found too few features
// (LowerThresholdIfStarved); returns whether any changed, with a line on stderr each.
bool LowerStarvedThresholds(const fs::path& database, std::vector<FeatureRun>& runs) {
  const ColmapViewGraph graph = ReadColmapViewGraph(database);
  bool changed = false;
  for (FeatureRun& run : runs) {
    std::vector<int> counts;
    for (const std::string& name : run.group->photos) {
      const auto count = graph.features.find(name);
      counts.push_back(count == graph.features.end() ? 0 : count->second);
    }
    std::nth_element(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2), counts.end());
    const int median = counts[counts.size() / 2];
    const std::optional<FeatureBudget> lower = LowerThresholdIfStarved(run.budget, median);
    if (!lower) continue;
    std::fprintf(stderr, "reconstruct: %s: %d features in the median photo, under a quarter of %d: SIFT again at "
                         "peak threshold %.4f\n", run.group->label.c_str(), median, run.budget.max_features,
                 lower->peak_threshold);
    run.budget = *lower;
    changed = true;
  }
  return changed;
}

// COLMAP reads a feature mask as MASKS/NAME.png with 0 = no features there: the user's
// masks, whatever their naming and format, rewritten so (0 and 255).
fs::path WriteFeatureMasks(const PhotoSurvey& survey, const ReconstructOptions& options, const fs::path& workspace) {
  const fs::path folder = workspace / "feature_masks";
  fs::create_directories(folder);
  Progress progress("feature masks", survey.photos.size());
  for (const std::string& name : survey.photos) {
    WriteImage(folder / (name + ".png"), ReadMask(RequireMask(options.masks, name)));
    progress.Advance();
  }
  return folder;
}

// "726 per photo (412-901); SIFT at 320 px (...)".
std::string DescribeFeatures(const fs::path& database, const std::vector<FeatureRun>& runs) {
  const ColmapViewGraph graph = ReadColmapViewGraph(database);
  if (graph.features.empty()) return "none";
  int low = std::numeric_limits<int>::max(), high = 0;
  double sum = 0;
  for (const auto& [name, count] : graph.features) {
    low = std::min(low, count);
    high = std::max(high, count);
    sum += count;
  }
  std::string budgets;
  for (const FeatureRun& run : runs) budgets += (budgets.empty() ? "" : "; ") + run.budget.Describe();
  return StrCat(std::lround(sum / static_cast<double>(graph.features.size())), " per photo (", low, "-", high,
                "); ", budgets);
}

// Visual words for a tree trained on the photos in `database`: about 100 per photo
// keeps retrieval selective, and k-means needs at least ten descriptors a word (COLMAP's
// builder crashes with fewer descriptors than words). Under 256 (the tree's branching),
// a tree retrieves nothing.
size_t VocabularyTreeWords(const fs::path& database, size_t photos) {
  size_t features = 0;
  for (const auto& [name, count] : ReadColmapViewGraph(database).features) features += static_cast<size_t>(count);
  const size_t training = features * std::min(photos, kVocabTreeTrainingPhotos) / std::max<size_t>(photos, 1);
  return std::min(std::clamp<size_t>(photos * 100, 1000, 65536), training / 10);
}

// The planned route: a first pass (few features on small copies, every pair) in its own
// database, the plan from its view graph, then the full features matched on the planned
// pairs only. With feature masks the first pass uses them too: on a turntable the room
// is the same in every photo and would link every pair. Returns the summary line.
std::string MatchByPlan(const ColmapInstallation& colmap, const PhotoSurvey& survey, const ReconstructOptions& options,
                        const fs::path& workspace, const fs::path& database, const fs::path& feature_masks,
                        const fs::path& pair_list, const std::vector<std::string>& match_args,
                        const std::string& threads) {
  const fs::path first_db = workspace / "first_pass.db";
  const std::vector<FeatureRun> runs = PlanFeatureRuns(survey, options, first_db, workspace, "first_pass_",
                                                       feature_masks, kFirstPassWorkingSize, kFirstPassFeatures,
                                                       threads);
  fs::remove(workspace / "first_pass_features.log");
  ExtractFeatures(colmap, runs, first_db, workspace / "first_pass_features.log", "first pass: features");
  const size_t n = survey.photos.size();
  // Blocks of 25 photos: COLMAP's matching costs less per pair in larger blocks.
  const size_t blocks = (n + 24) / 25;
  const LogProgress first = MatchingProgress("first pass: matching (blocks)", blocks * blocks);
  fs::remove(workspace / "first_pass_matcher.log");
  RunColmap(colmap, "exhaustive_matcher",
            {"--database_path", first_db.string(), "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads",
             threads, "--ExhaustiveMatching.block_size", "25"},
            workspace / "first_pass_matcher.log", &first);
  MatchingPlan plan = PlanMatchingPairs(survey.capture_order, ReadColmapViewGraph(first_db));
  const fs::path log = workspace / "matches_importer.log";
  fs::remove(log);
  MatchListedPairs(colmap, plan.pairs, match_args, workspace, log, "matching (planned pairs)");
  // The second look was the full features with the weak partners: photos it left with too
  // few partners are matched with every photo now, and only they.
  if (!plan.second_look.empty()) {
    const std::vector<std::pair<std::string, std::string>> last_resort =
        EveryPairForTheStillStarved(survey.capture_order, ReadColmapViewGraph(database), plan);
    if (!last_resort.empty()) {
      MatchListedPairs(colmap, last_resort, match_args, workspace, log, "matching (still without partners: every photo)");
    }
  }
  WriteFileAtomically(pair_list, PairListText(plan));
  return StrCat("plan: ", plan.Describe(n), ", guided; capture order from ", survey.capture_order_source);
}

// Without --masks (and without --mesh), the object's masks estimated from the photos
// (mask_estimate.h) into the workspace, for the proxy and the bundle. None when asked
// not to, or when the cameras do not look at one place: then nothing says where the
// object is.
ProxyMasks EstimateMasksUnlessGiven(const ColmapModel& model, const ReconstructOptions& options,
                                  const fs::path& workspace, double pixel_scale, int threads,
                                  const WorkspaceStage* upstream, ReconstructSummary& summary) {
  if (!options.masks.empty()) {
    return {options.masks, "given " + fs::absolute(options.masks).lexically_normal().string()};
  }
  if (!options.mesh.empty() || !options.estimate_masks) return {};
  MaskEstimateOptions estimate;
  estimate.threads = threads;
  WorkspaceStage stage(workspace, "masks", estimate.Key(), upstream, summary.stages);
  const fs::path folder = workspace / "estimated_masks";
  const StageNote note(workspace / "estimated_masks.txt");
  if (stage.Done() && fs::is_directory(folder) && note.Exists()) {
    summary.masks = note.Read();
    stage.Finish(true);
    return {folder, stage.key(), true};
  }
  // The same points the proxy is made from: reliable ones, inside the ball for the object.
  const std::optional<EstimatedMasks> made =
      EstimateObjectMasksWhereCamerasLook(model, options.photos, 2.0 * pixel_scale, folder, estimate);
  if (!made) {
    summary.masks = kNoObjectToMask;
    stage.Finish(false);
    return {};
  }
  summary.masks = made->Describe();
  note.Write(summary.masks);
  if (!Progress::Quiet()) std::fprintf(stderr, "reconstruct: masks %s\n", summary.masks.c_str());
  stage.Finish(false);
  return {folder, stage.key(), true};
}

// A length in working-size pixels as COLMAP is given it: in full-size pixels.
std::string FullPixels(double working_pixels, double pixel_scale) {
  return std::to_string(working_pixels * pixel_scale);
}

struct MatchingRoute {
  std::string name;         // "exhaustive", "plan" or "vocab-tree"
  size_t visual_words = 0;  // the vocabulary tree's size; 0 for the other routes
};

// auto: every pair for few photos, a plan from a first pass for more, the vocabulary tree
// for many; every pair where a plan or a tree cannot work.
MatchingRoute ChooseMatchingRoute(const ReconstructRun& run) {
  const std::vector<std::string>& photos = run.survey.photos;
  std::string route = run.options.matcher;
  if (route == "auto") {
    route = photos.size() <= kMaxExhaustivePhotos ? "exhaustive"
            : photos.size() <= kMaxPlannedPhotos  ? "plan"
                                                  : "vocab-tree";
  }
  // COLMAP's pair list separates names by a space.
  const bool names_with_spaces = std::any_of(photos.begin(), photos.end(), [](const std::string& p) {
    return p.find(' ') != std::string::npos;
  });
  if (route == "plan" && names_with_spaces) {
    std::fprintf(stderr, "reconstruct: photo names with spaces: matching every pair instead of a plan\n");
    route = "exhaustive";
  }
  const size_t visual_words = route == "vocab-tree" ? VocabularyTreeWords(run.database, photos.size()) : 0;
  if (route == "vocab-tree" && visual_words < 256) {
    std::fprintf(stderr, "reconstruct: too few features for a vocabulary tree; matching every pair\n");
    return {"exhaustive", 0};
  }
  return {route, visual_words};
}

// Which photos the mapper placed; an error when it placed under half of them.
void CheckRegistration(const ReconstructRun& run, const ColmapModel& model) {
  ReconstructSummary& summary = run.summary;
  const std::vector<std::string>& photos = run.survey.photos;
  if (model.images.empty()) {
    throw Error(StrCat("reconstruct: COLMAP registered none of the ", photos.size(), " photos (logs in ",
                       run.workspace.string(), "); try more overlap between photos, more texture, or masks"));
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
                       summary.unregistered.size() - 1, " more (logs in ", run.workspace.string(),
                       "); try more overlap, masks, or fewer reflective views"));
  }
  if (!summary.unregistered.empty()) {
    std::string names;
    for (size_t i = 0; i < summary.unregistered.size() && i < 10; ++i) names += " " + summary.unregistered[i];
    std::fprintf(stderr, "reconstruct: %zu photos not registered:%s%s\n", summary.unregistered.size(),
                 names.c_str(), summary.unregistered.size() > 10 ? " ..." : "");
  }
}

}  // namespace

Features ExtractFeaturesStage(const ReconstructRun& run) {
  const ReconstructOptions& options = run.options;
  ReconstructSummary& summary = run.summary;
  const fs::path feature_masks = options.mask_features ? run.workspace / "feature_masks" : fs::path();
  std::vector<FeatureRun> feature_runs = PlanFeatureRuns(run.survey, options, run.database, run.workspace, "",
                                                         feature_masks, options.working_size, 0, std::to_string(run.threads));
  // Masks enter the features only through --mask-features: otherwise a user who fixes
  // a mask reruns the proxy, not the whole reconstruction.
  std::string feature_inputs = options.mask_features ? summary.masks + "\n" : std::string("\n");
  for (const FeatureRun& r : feature_runs) feature_inputs += Join(r.Args()) + Join(r.group->photos);
  feature_inputs += "\nthe cap held (KeepCoarsestFeatures)";  // features of earlier versions passed it
  const std::string tool = StrCat("colmap ", run.colmap.version, run.colmap.cuda ? " CUDA" : "", "\n");
  WorkspaceStage features(run.workspace, "features", tool + feature_inputs, nullptr, summary.stages);
  const bool features_done = features.Done() && fs::exists(run.database);
  const StageNote note(run.workspace / "features.txt");
  if (!features_done || !note.Exists()) {
    if (options.mask_features) WriteFeatureMasks(run.survey, options, run.workspace);
    const fs::path log = run.workspace / "feature_extractor.log";
    fs::remove(log);
    ExtractFeatures(run.colmap, feature_runs, run.database, log, "features");
    // At most twice: 0.0067 -> 0.0033 -> 0.002.
    for (int retry = 0; retry < 2 && LowerStarvedThresholds(run.database, feature_runs); ++retry) {
      ExtractFeatures(run.colmap, feature_runs, run.database, log, "features (lower threshold)");
    }
    note.Write(DescribeFeatures(run.database, feature_runs));
  }
  features.Finish(features_done);
  summary.features = note.Read();
  if (!Progress::Quiet()) std::fprintf(stderr, "reconstruct: features %s\n", summary.features.c_str());
  const double pixel_scale = FullPixelsPerWorkingPixel(feature_runs);
  return {std::move(features), feature_masks, pixel_scale};
}

WorkspaceStage MatchStage(const ReconstructRun& run, const Features& features) {
  const ReconstructOptions& options = run.options;
  ReconstructSummary& summary = run.summary;
  const std::vector<std::string>& photos = run.survey.photos;
  const MatchingRoute chosen = ChooseMatchingRoute(run);
  const std::string& route = chosen.name;
  const std::vector<std::string> sift_args = {"--database_path", run.database.string(), "--SiftMatching.use_gpu", "0",
                                              "--SiftMatching.guided_matching", "1",
                                              "--SiftMatching.num_threads", std::to_string(run.threads),
                                              "--SiftMatching.max_error", FullPixels(4.0, features.pixel_scale)};  // COLMAP's 4 px
  const fs::path vocab_tree = run.workspace / "vocab_tree.bin";
  const fs::path pair_list = run.workspace / "matching_pairs.txt";
  std::vector<std::string> match_args = sift_args;
  if (route == "exhaustive") {
    // Small blocks: the same pairs, but progress in finer steps.
    match_args.insert(match_args.end(), {"--ExhaustiveMatching.block_size", "10"});
  } else if (route == "plan") {
    match_args.insert(match_args.end(), {"--match_type", "pairs"});  // the list: per chunk, below
  } else {
    match_args.insert(match_args.end(), {"--VocabTreeMatching.vocab_tree_path", vocab_tree.string(),
                                         "--VocabTreeMatching.num_images", std::to_string(kVocabTreeNeighbours)});
  }
  WorkspaceStage matching(run.workspace, "matching", route + "\n" + Join(match_args), &features.stage, summary.stages);
  const StageNote plan_note(run.workspace / "matching_plan.txt");
  const bool matching_done = matching.Done() && (route != "plan" || plan_note.Exists());
  const size_t all_pairs = photos.size() * (photos.size() - 1) / 2;
  if (route == "exhaustive") summary.matcher = StrCat("exhaustive (", all_pairs, " pairs), guided");
  if (route == "vocab-tree") {
    summary.matcher = StrCat("vocabulary tree trained on ", std::min<size_t>(photos.size(), kVocabTreeTrainingPhotos),
                             " photos, ", kVocabTreeNeighbours, " nearest per photo, guided");
  }
  if (matching_done && route == "plan") summary.matcher = plan_note.Read();
  if (!matching_done) {
    ClearColmapMatches(run.database);  // matchers skip pairs that have matches: other options would not apply
    if (route == "exhaustive") {
      const size_t blocks = (photos.size() + 9) / 10;
      const LogProgress progress = MatchingProgress("matching (blocks)", blocks * blocks);
      RunColmap(run.colmap, "exhaustive_matcher", match_args, run.workspace / "exhaustive_matcher.log", &progress);
    } else if (route == "plan") {
      if (options.mask_features && !fs::is_directory(features.masks)) WriteFeatureMasks(run.survey, options, run.workspace);
      summary.matcher = MatchByPlan(run.colmap, run.survey, options, run.workspace, run.database, features.masks,
                                    pair_list, match_args, std::to_string(run.threads));
      plan_note.Write(summary.matcher);
    } else {
      RunColmap(run.colmap, "vocab_tree_builder",
                {"--database_path", run.database.string(), "--vocab_tree_path", vocab_tree.string(),
                 "--num_visual_words", std::to_string(chosen.visual_words),
                 // COLMAP 3.8 refuses a sample larger than the photos.
                 "--max_num_images", std::to_string(std::min<size_t>(photos.size(), kVocabTreeTrainingPhotos))},
                run.workspace / "vocab_tree_builder.log");
      const LogProgress progress = MatchingProgress("matching (photos)", photos.size());
      RunColmap(run.colmap, "vocab_tree_matcher", match_args, run.workspace / "vocab_tree_matcher.log", &progress);
    }
  }
  matching.Finish(matching_done);
  return matching;
}

Mapping MapStage(const ReconstructRun& run, const WorkspaceStage& matching, double pixel_scale) {
  const ReconstructOptions& options = run.options;
  const std::vector<std::string>& photos = run.survey.photos;
  const fs::path sparse = run.workspace / "sparse";
  const fs::path relaxed = run.workspace / "sparse_relaxed";
  const auto scaled = [&](double working_pixels) { return FullPixels(working_pixels, pixel_scale); };
  // COLMAP's defaults (4 px to start and merge tracks, 12 px for a new photo's pose),
  // in working-size pixels.
  const std::vector<std::string> tolerances = {
      "--Mapper.filter_max_reproj_error", scaled(options.max_reprojection_error), "--Mapper.init_max_error", scaled(4.0),
      "--Mapper.abs_pose_max_error", scaled(12.0), "--Mapper.tri_merge_max_reproj_error", scaled(4.0),
      "--Mapper.tri_complete_max_reproj_error", scaled(4.0)};
  WorkspaceStage mapping(run.workspace, "mapping", Join(tolerances), &matching, run.summary.stages);
  const bool mapping_done = mapping.Done();
  if (!mapping_done) {
    const auto map = [&](const fs::path& out, std::vector<std::string> extra, const char* log) {
      fs::remove_all(out);
      fs::create_directories(out);
      std::vector<std::string> args = {"--database_path", run.database.string(), "--image_path",
                                       fs::absolute(options.photos).lexically_normal().string(), "--output_path", out.string(),
                                       "--Mapper.num_threads", std::to_string(run.threads)};
      // Reflections give matches that fit no single 3-D point; COLMAP's 4 px filter lets
      // them bend the poses (hence --max-reprojection-error, 1.5 px).
      args.insert(args.end(), tolerances.begin(), tolerances.end());
      args.insert(args.end(), extra.begin(), extra.end());
      try {
        const LogProgress progress = MappingProgress(photos.size());
        RunColmap(run.colmap, "mapper", args, run.workspace / log, &progress);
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
  CheckRegistration(run, model);
  return {std::move(mapping), std::move(model), tolerances};
}

// The simplest camera model the residuals ask for, then the tracks the last adjustment
// can trust.
Intrinsics IntrinsicsStage(const ReconstructRun& run, Mapping mapping) {
  const ReconstructOptions& options = run.options;
  ReconstructSummary& summary = run.summary;
  ColmapModel model = std::move(mapping.model);
  const fs::path final_model = run.workspace / "sparse_final";
  const std::string intrinsics_key = options.camera_model + (options.filter_tracks ? " tracks filtered" : "");
  WorkspaceStage intrinsics(run.workspace, "intrinsics", intrinsics_key, &mapping.stage, summary.stages);
  const StageNote camera_note(run.workspace / "camera_model.txt"), tracks_note(run.workspace / "tracks.txt");
  const bool intrinsics_done =
      intrinsics.Done() && fs::exists(final_model / "cameras.bin") && camera_note.Exists() && tracks_note.Exists();
  if (intrinsics_done) {
    model = ReadColmapModel(final_model);
    summary.camera_model = camera_note.Read();
    summary.tracks = tracks_note.Read();
  } else {
    // The principal point moves only where the chosen model moved it: where the richer
    // models were refused, it is because it wandered (a tilt every camera shares).
    bool principal_point_refined = false;
    if (options.camera_model == "auto") {
      const CameraModelChoice choice = SelectCameraModel(model, run.colmap, run.workspace);
      summary.camera_model = choice.Reason();
      principal_point_refined = choice.trials.size() > 1 && choice.trials[1].accepted;
    } else {
      summary.camera_model = options.camera_model + ": as asked (--camera-model)";
    }
    if (options.filter_tracks) {
      // Triangulated with the mapper's tolerances, so the points are the mapper's kind.
      std::vector<std::string> args = {"--Mapper.num_threads", std::to_string(run.threads)};
      args.insert(args.end(), mapping.tolerances.begin(), mapping.tolerances.end());
      const Retriangulation again{run.database, fs::absolute(options.photos).lexically_normal(), args};
      TrackFilter track_filter;
      track_filter.refine_principal_point = principal_point_refined;
      summary.tracks = TightenTracks(model, run.colmap, run.workspace, again, track_filter).Describe();
    } else {
      summary.tracks = "as mapped";
    }
    fs::remove_all(final_model);
    WriteColmapBinary(model, final_model);
    camera_note.Write(summary.camera_model);
    tracks_note.Write(summary.tracks);
  }
  if (!Progress::Quiet()) std::fprintf(stderr, "reconstruct: camera model %s\n", summary.camera_model.c_str());
  intrinsics.Finish(intrinsics_done);
  return {std::move(intrinsics), std::move(model), final_model};
}

// The masks (given or estimated), then the proxy: --mesh, or made from the points.
Proxy ProxyStage(const ReconstructRun& run, const Intrinsics& intrinsics, double pixel_scale) {
  const ReconstructOptions& options = run.options;
  ReconstructSummary& summary = run.summary;
  ProxyMasks masks = EstimateMasksUnlessGiven(intrinsics.model, options, run.workspace, pixel_scale,
                                              run.threads, &intrinsics.stage, summary);
  const std::string proxy_inputs = options.mesh.empty()
                                       ? StrCat("poisson\n", masks.key, "\n", options.proxy,
                                                options.surface == ProxySurface::kPoisson ? "" : StrCat("\n", ProxySurfaceName(options.surface)))
                                       : "mesh " + fs::absolute(options.mesh).lexically_normal().string();
  Proxy out{WorkspaceStage(run.workspace, "proxy", proxy_inputs, &intrinsics.stage, summary.stages), std::move(masks),
            {}, std::nullopt};
  bool proxy_reused = options.mesh.empty();  // until poisson_mesher has to run
  if (!options.mesh.empty()) {
    out.mesh = ReadPly(options.mesh);
    summary.proxy_route = "--mesh " + options.mesh.string();
  } else {
    const bool dense = options.proxy == "dense" || (options.proxy == "auto" && run.colmap.cuda);
    PointProxyInputs in;
    in.model = &intrinsics.model;
    if (dense) {
      in.dense = DenseStereoPoints(run.colmap, intrinsics.folder, fs::absolute(options.photos).lexically_normal(),
                                   run.workspace, 2000);
    }
    in.masks = out.masks.folder;
    in.masks_estimated = out.masks.estimated;
    in.max_error_px = 2.0 * pixel_scale;
    in.threads = run.threads;
    in.workspace = run.workspace;
    in.reuse = true;  // Poisson's meshes of the very same points, whichever surface's stage made them
    in.surface = options.surface;
    PointProxy point_proxy = MeshProxyFromPoints(run.colmap, in);
    proxy_reused = !point_proxy.ran;
    out.mesh = std::move(point_proxy.mesh);
    summary.proxy_route = point_proxy.route;
    if (point_proxy.cut) out.cut = ProxyAlternative{"visibility", std::move(*point_proxy.cut), point_proxy.cut_route};
  }
  out.stage.Finish(proxy_reused);
  return out;
}

// The undistorted photos, their masks and the proxy as the bundle, atomically; with
// --surface auto the surface its photos prefer, with --refine-seconds the proxy refined.
void BundleStage(const ReconstructRun& run, const Intrinsics& intrinsics, Proxy& proxy, double pixel_scale) {
  const ReconstructOptions& options = run.options;
  ReconstructSummary& summary = run.summary;
  WorkspaceStage bundle_stage(run.workspace, "bundle", "", &proxy.stage, summary.stages);
  const Provenance provenance =
      CommandProvenance("ulr reconstruct", {options.photos.string()},
                        nlohmann::json{{"camera_model", summary.camera_model},
                                       {"tracks", summary.tracks},
                                       {"matcher", summary.matcher},
                                       {"features", summary.features},
                                       {"masks", summary.masks},
                                       {"max_reprojection_error_px", options.max_reprojection_error},
                                       {"full_pixels_per_working_pixel", pixel_scale},
                                       {"cameras", run.survey.groups.size()},
                                       {"proxy", summary.proxy_route},
                                       {"surface", ProxySurfaceName(options.surface)},
                                       {"registered", summary.registered},
                                       {"photos", summary.photos},
                                       {"holdout_every", options.holdout_every}}.dump(),
                        {{"colmap", run.colmap.version + (run.colmap.cuda ? " (CUDA)" : " (no CUDA)")}});
  AtomicDirectory out(options.output, {options.force, {kBundleFileName}});
  WriteBundleFromColmap({&intrinsics.model, options.photos, proxy.masks.folder, proxy.mesh, options.holdout_every,
                         options.max_size},
                        out.staging(), provenance);
  if (proxy.cut) {
    summary.surface_choice = KeepTheProxyThePhotosPrefer(out.staging(), "poisson", std::move(*proxy.cut), summary.proxy_route);
  }
  summary.refinement = "not run";
  if (options.refine_seconds > 0 && options.mesh.empty()) {
    // On the undistorted bundle: pinhole views, their masks, the re-centred frame.
    Bundle staged = ReadBundle(out.staging());
    RefinementOptions refinement;
    refinement.seconds = options.refine_seconds;
    summary.refinement = RefineProxy(staged, out.staging(), refinement).Describe();
    RecordOption(staged.provenance, "refinement", summary.refinement);
    WriteBundle(staged, out.staging());
  }
  // Last: the gains are fitted on the bundle's final proxy.
  summary.appearance = AdjustBundleAppearance(out.staging(), options.appearance).result.Describe();
  out.Commit();
  bundle_stage.Finish(false);
  summary.output = out.destination();
}

}  // namespace ulr
