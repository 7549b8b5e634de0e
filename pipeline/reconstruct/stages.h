// The stages of `ulr reconstruct`, in the order RunReconstruct calls them: features,
// matching, mapping, intrinsics, proxy, bundle. Each takes the run's shared context and
// what the stage before it returned, is resumable in the workspace (workspace_stage.h)
// and records its time and what it did in the run's summary.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/colmap/colmap_model.h"
#include "io/geometry/mesh.h"
#include "pipeline/colmap/colmap_cli.h"
#include "pipeline/eval/proxy_choice.h"
#include "pipeline/reconstruct/photo_survey.h"
#include "pipeline/reconstruct/reconstruct.h"
#include "pipeline/reconstruct/workspace_stage.h"

namespace ulr {

// The masks the proxy and the bundle use, and what made them (for the proxy stage's key:
// new estimates rerun the proxy even where their summary reads the same).
struct ProxyMasks {
  std::filesystem::path folder;  // empty: none
  std::string key;
  bool estimated = false;  // made by EstimateObjectMasks, not given
};

// What every stage of one reconstruction shares.
struct ReconstructRun {
  const ReconstructOptions& options;
  const PhotoSurvey& survey;
  const ColmapInstallation& colmap;
  std::filesystem::path workspace;  // absolute: every path COLMAP is given inside it is spelled one way
  int threads = 1;                   // COLMAP's and ours (WorkerThreads: 0 resolved to the cores)
  std::filesystem::path database;    // COLMAP's, in the workspace
  ReconstructSummary& summary;
};

// Each stage's result: its workspace stage (the next one's upstream) and what it made.
struct Features {
  WorkspaceStage stage;
  std::filesystem::path masks;  // --mask-features: the photos' masks as COLMAP reads them; else empty
  double pixel_scale = 1.0;     // full-size pixels per working-size pixel
};

struct Mapping {
  WorkspaceStage stage;
  ColmapModel model;                    // the largest model, of the first run or the relaxed retry
  std::vector<std::string> tolerances;  // the mapper's reprojection tolerances, as given to COLMAP
};

struct Intrinsics {
  WorkspaceStage stage;
  ColmapModel model;             // the final cameras and points
  std::filesystem::path folder;  // where the final model is written, in COLMAP's binary format
};

struct Proxy {
  WorkspaceStage stage;
  ProxyMasks masks;
  TriangleMesh mesh;
  std::optional<ProxyAlternative> cut;  // --surface auto: the visibility cut's surface, to choose from
};

// SIFT on working-size copies of the photos, one COLMAP run per camera group, the
// threshold lowered where a photo starves.
Features ExtractFeaturesStage(const ReconstructRun& run);

// The matching route --matcher chooses (ChooseMatchingRoute): every pair, a plan from a
// cheap first pass, or a vocabulary tree.
WorkspaceStage MatchStage(const ReconstructRun& run, const Features& features);

// COLMAP's mapper (retried with relaxed tolerances where it places too few photos);
// throws when it placed under half of them.
Mapping MapStage(const ReconstructRun& run, const WorkspaceStage& matching, double pixel_scale);

// The simplest camera model the residuals ask for, then the tracks the last adjustment
// can trust.
Intrinsics IntrinsicsStage(const ReconstructRun& run, Mapping mapping);

// The masks (given or estimated), then the proxy: --mesh, or made from the points.
Proxy ProxyStage(const ReconstructRun& run, const Intrinsics& intrinsics, double pixel_scale);

// The undistorted photos, their masks and the proxy as the bundle, atomically; with
// --surface auto the surface its photos prefer, with --refine-seconds the proxy refined.
void BundleStage(const ReconstructRun& run, const Intrinsics& intrinsics, Proxy& proxy, double pixel_scale);

}  // namespace ulr
