// `ulr eval`: render at held-out views and compare with reference photos.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/image_metrics.h"
#include "render/lumigraph_renderer.h"

namespace ulr {

struct EvalOptions {
  std::filesystem::path bundle;     // bundle directory
  // Reference views: a directory with colmap/ (PINHOLE cameras), images/ and optional
  // masks/ (as `ulr synth` writes OUT/test). Empty: the bundle's held-out views.
  std::filesystem::path reference;
  std::filesystem::path json;       // write the scores here too (optional)
  std::filesystem::path pictures;   // write reference | render | error pictures here (optional)
  BlendSettings blend;
  LumigraphLoadOptions load;
  bool force = false;               // replace an earlier pictures directory
  // Compare camera poses with this reference (a bundle or a COLMAP model, matched by
  // image name) instead of rendering: after a similarity alignment, see pose_comparison.h.
  std::filesystem::path poses;
};

struct ViewScore {
  std::string name;
  ImageScores scores;
  double ms;
};

struct EvalReport {
  std::vector<ViewScore> views;
  double mean_psnr_db = 0.0;
  double mean_ssim = 0.0;
  double ms_per_frame = 0.0;
  double alpha = 0.0;
  std::string mode;
  bool occlusion = true;
  int texture_size = 0;
  std::string gl_description;
};

EvalReport RunEval(const EvalOptions& options);
std::string EvalReportJson(const EvalReport& report);
std::string FormatEvalReport(const EvalReport& report);

}  // namespace ulr
