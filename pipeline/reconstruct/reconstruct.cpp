#include "pipeline/reconstruct/reconstruct.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "io/core/error.h"
#include "io/core/format.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/colmap/workspace.h"
#include "pipeline/reconstruct/input_checks.h"
#include "pipeline/reconstruct/stages.h"

namespace ulr {
namespace fs = std::filesystem;

void ReconstructOptions::Check() const {
  if (photos.empty() || output.empty()) throw Error("reconstruct: a photo folder and an output are required");
  if (!fs::is_directory(photos)) ThrowIn(photos, "not a folder of photos");
  if (!masks.empty() && !fs::is_directory(masks)) ThrowIn(masks, "not a mask folder");
  if (mask_features && masks.empty()) throw Error("--mask-features needs --masks");
  if (holdout_every < 0 || holdout_every == 1) throw Error("--holdout-every: 0 or at least 2");
  if (!(refine_seconds >= 0 && refine_seconds <= 86400)) throw Error("--refine-seconds: 0 (off) to 86400");
  if (threads < 0) throw Error("--threads: must be >= 0");
  if (camera_model != "auto" && !CameraModelFromName(camera_model)) {
    throw Error(StrCat("--camera-model: '", camera_model, "' is not a COLMAP camera model (or auto)"));
  }
  if (!(max_reprojection_error > 0)) throw Error("--max-reprojection-error: must be > 0");
  if (proxy != "auto" && proxy != "sparse" && proxy != "dense") {
    throw Error(StrCat("--proxy: '", proxy, "' (choose auto, sparse or dense)"));
  }
  if (matcher != "auto" && matcher != "exhaustive" && matcher != "plan" && matcher != "vocab-tree") {
    throw Error(StrCat("--matcher: '", matcher, "' (choose auto, exhaustive, plan or vocab-tree)"));
  }
  if (working_size < 0) throw Error("--working-size: must be >= 0 (0: 2000 px)");
  if (working_size > 0 && working_size < 200) throw Error("--working-size: at least 200 px");
  if (max_size < 0) throw Error("--max-size: must be >= 0 (0: keep)");
  appearance.Check();
}

ReconstructSummary RunReconstruct(const ReconstructOptions& options) {
  // Everything checked before COLMAP first runs; every problem at once.
  const auto inputs_start = std::chrono::steady_clock::now();
  const CheckedInputs inputs = CheckReconstructInputs(options);
  const double inputs_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - inputs_start).count();
  for (const std::string& w : inputs.warnings) std::fprintf(stderr, "reconstruct: %s\n", w.c_str());
  const ColmapInstallation colmap = FindColmap();
  CheckColmapVersion(colmap);
  ReconstructSummary summary;
  summary.photos = static_cast<int>(inputs.survey.photos.size());
  summary.colmap_version = colmap.version;
  summary.masks = inputs.masks;
  summary.stages.push_back({"inputs", inputs_seconds, false});
  // Absolute, so that every path COLMAP is given inside it is spelled one way, whichever
  // way it was typed (the stages' keys then hold them relative to it).
  const fs::path workspace = fs::absolute(PrepareWorkspace(options.output, options.workspace)).lexically_normal();
  const ReconstructRun run{options, inputs.survey, colmap, workspace, WorkerThreads(options.threads),
                           workspace / "database.db", summary};

  const Features features = ExtractFeaturesStage(run);
  const WorkspaceStage matching = MatchStage(run, features);
  const Intrinsics intrinsics = IntrinsicsStage(run, MapStage(run, matching, features.pixel_scale));
  Proxy proxy = ProxyStage(run, intrinsics, features.pixel_scale);
  BundleStage(run, intrinsics, proxy, features.pixel_scale);
  return summary;
}

std::string FormatReconstructSummary(const ReconstructSummary& s) {
  std::ostringstream out;
  out << "wrote " << s.output.string() << ": COLMAP " << s.colmap_version << " registered " << s.registered
      << " of " << s.photos << " photos";
  if (!s.unregistered.empty()) out << " (left out: " << s.unregistered.front() << ", ...)";
  out << "; proxy: " << s.proxy_route << "\n  camera model " << s.camera_model << "\n  tracks: " << s.tracks
      << "\n  features: " << s.features << "\n  matching: " << s.matcher << "\n";
  if (!s.masks.empty()) out << "  masks: " << s.masks << "\n";
  if (!s.surface_choice.empty()) out << "  surface: " << s.surface_choice << "\n";
  out << "  refinement: " << s.refinement << "\n";
  if (!s.appearance.empty()) out << "  appearance: " << s.appearance << "\n";
  for (const StageTime& t : s.stages) {
    out << "  " << t.stage << ": " << t.seconds << " s" << (t.reused ? " (reused)" : "") << "\n";
  }
  return out.str();
}

}  // namespace ulr
