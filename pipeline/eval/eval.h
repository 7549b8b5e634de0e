// `ulr eval`: render at held-out views and compare with reference photos.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/geometry/surface_distance.h"
#include "pipeline/eval/depth_agreement.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/eval/pose_comparison.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {

struct EvalOptions {
  std::filesystem::path bundle;     // bundle directory
  // Reference views: a directory with colmap/ (PINHOLE cameras), images/ and optional
  // masks/ (as `ulr synth` writes OUT/test). Empty: the bundle's held-out views.
  std::filesystem::path reference;
  // Write the scores here too (optional). An existing file is replaced only with
  // --force, and only an earlier eval report; never inside the bundle or the reference.
  std::filesystem::path json;
  std::filesystem::path pictures;   // write reference | render | error pictures here (optional; same rules)
  BlendSettings blend;
  LumigraphLoadOptions load;
  bool force = false;               // replace an earlier report (--json) or pictures directory
  // Compare camera poses with this reference (a bundle or a COLMAP model, matched by
  // image name) instead of rendering: after a similarity alignment, see pose_comparison.h.
  // A reference bundle's mesh is compared with the proxy too (chamfer distance).
  std::filesystem::path poses;
  // The reference views are in this bundle's or COLMAP model's frame (e.g. `ulr synth`'s
  // OUT/bundle next to OUT/test), not the scored bundle's: they are carried into it by
  // the similarity that best aligns the two sets of cameras (matched by image name).
  // Empty: the reference is in the bundle's frame already.
  std::filesystem::path align_to;
  void Check() const;  // throws ulr::Error naming the bad option
};

struct ViewScore {
  std::string name;
  ImageScores scores;
  double ms;              // wall clock: drawing, waiting for the GPU, reading the pixels back
  double gpu_ms = 0.0;    // the GPU's own time for the drawing (GL_TIME_ELAPSED)
  double readback_ms = 0.0;  // reading the float pixels back, after the drawing finished
  double selection_ms = 0.0; // view selection on the CPU (depth readback, lists, upload), inside ms
  double views_per_tile = 0.0;  // views in a covered tile's list (0: no selection)
  double fallback_share = 0.0;  // drawn pixels that blended every view, not their tile's list
  double coverage = -1;  // share of the reference mask the proxy covers; -1: no mask
  MatchedScore matched;  // PSNR with the reference photo's own exposure and white balance matched
};

struct EvalReport {
  std::vector<ViewScore> views;
  double mean_psnr_db = 0.0;
  double mean_psnr_matched_db = 0.0;  // ViewScore::matched, the mean
  double mean_ssim = 0.0;
  double ms_per_frame = 0.0;
  double gpu_ms_per_frame = 0.0;
  double readback_ms_per_frame = 0.0;
  double selection_ms_per_frame = 0.0;
  double views_per_tile = 0.0;      // mean over the frames; 0: no selection
  double fallback_share = 0.0;      // mean over the frames
  double max_dropped_weight = 0.0;  // the selection's budget
  int selection_tile = 0;           // 0: no selection
  size_t view_count = 0;            // views in the bundle
  double min_coverage = -1;  // the least ViewScore::coverage; -1: no view has a mask
  double alpha = 0.0;
  std::string mode;
  bool occlusion = true;
  int texture_size = 0;
  std::string gl_description;
  std::optional<Similarity3> reference_from_bundle;  // with EvalOptions::align_to
  size_t aligned_cameras = 0;                        // the cameras that alignment used
};

EvalReport RunEval(const EvalOptions& options);

// `ulr eval BUNDLE --poses REFERENCE`: the bundle's cameras against the reference's and,
// where the reference is a bundle (e.g. `ulr synth`'s ground truth), its proxy mesh
// against the reference mesh, carried through the same similarity: as surfaces (chamfer)
// and as each view sees them (the share of its mask whose proxy depth is wrong).
struct ViewDepth {
  std::string name;
  DepthAgreement depth;
};
struct GeometryComparison {
  PoseComparison poses;
  double reference_radius = 0.0;         // errors are reported relative to this
  std::optional<ChamferDistance> proxy;  // reference units
  // Proxy depth off the reference mesh's by more than this share of the reference radius
  // (or no proxy) is wrong.
  double depth_tolerance_share = 0.01;
  std::vector<ViewDepth> depth;          // per view, where the reference has a mesh
  double WorstDepthWrongShare() const;   // the largest share of a view's mask that is depth-wrong (0: no views)
};
// `views`: reference views in the reference's frame (a directory as for --reference, e.g.
// `ulr synth`'s OUT/test beside OUT/bundle); empty: the bundle's held-out views, carried
// into the reference by the similarity (no views, no depth check).
GeometryComparison CompareGeometry(const std::filesystem::path& bundle, const std::filesystem::path& reference,
                                   const std::filesystem::path& views = {});
std::string FormatGeometryComparison(const GeometryComparison& comparison);
std::string GeometryComparisonJson(const GeometryComparison& comparison);
// `ulr eval --poses`: the comparison, and with `options.json` its JSON (the same output
// rules as a rendered report).
GeometryComparison RunGeometryComparison(const EvalOptions& options);
std::string EvalReportJson(const EvalReport& report);
std::string FormatEvalReport(const EvalReport& report);

}  // namespace ulr
