// `ulr bench`: speed against error. Renders the held-out (or reference) views under the
// settings that trade one for the other — view selection's dropped-weight budget, the
// blend mode, texture size, output size, every Nth view — and reports ms per frame,
// held-out PSNR and GPU memory for each, with the Pareto front (no other setting both
// faster and better) marked; within a time or memory budget it names the best setting
// as a ready `ulr render` command line.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {

struct BenchOptions {
  std::filesystem::path bundle;     // bundle directory
  std::filesystem::path reference;  // as `ulr eval --reference`; empty: the held-out views
  std::filesystem::path json;       // write the table as JSON here (optional)
  std::filesystem::path plot;       // write ms per frame against PSNR as SVG here (optional)
  bool force = false;               // replace an earlier --json / --plot
  BlendSettings blend;              // the base setting; each sweep varies one thing of it
  LumigraphLoadOptions load;        // the base textures and views
  std::vector<double> budgets = {0.0, 0.001, 0.01, 0.05, 0.2};  // --max-dropped-weight values
  std::vector<double> texture_scales = {0.5, 0.25};  // of the base texture size
  std::vector<double> output_scales = {0.5, 0.25};   // of the reference views' size (upscaled to score)
  std::vector<int> view_strides = {2, 4};            // every Nth view
  bool modes = true;                // Buehler and diffuse beside the base mode
  int repeats = 2;                  // each setting's frames are timed this often; the fastest counts
  double budget_ms = 0.0;           // name the best setting within this ms per frame (0: no limit)
  double budget_mb = 0.0;           // ... and within this GPU memory, MiB (0: no limit)
  void Check() const;               // throws ulr::Error naming the bad option
};

struct BenchSetting {
  std::string label;               // what this setting varies, e.g. "budget 0.01"
  BlendSettings blend;
  int texture_size = 0;            // requested (the memory budget may lower it)
  int view_stride = 1;
  double output_scale = 1.0;
};

struct BenchResult {
  BenchSetting setting;
  int texture_size = 0;            // what the GPU holds
  size_t views = 0;                // views loaded
  double ms_per_frame = 0.0;       // wall clock, draw and readback; the fastest repeat's mean
  double gpu_ms_per_frame = 0.0;   // GL_TIME_ELAPSED, same repeat
  double psnr_db = 0.0;            // mean over the reference views, inside their masks
  double psnr_matched_db = 0.0;    // ... with each reference's own exposure matched (image_metrics.h, ScoreMatched)
  double ssim = 0.0;
  double gpu_mib = 0.0;            // views and depth maps on the GPU
  double views_per_tile = 0.0;     // view selection's list length (0: no selection)
  bool pareto = false;             // no other result is both faster and better
};

struct BenchReport {
  std::vector<BenchResult> results;
  int output_width = 0;             // the first reference view's size
  int output_height = 0;
  std::string gl_description;
  int picked = -1;                  // index of the best result within the budgets; -1: none asked or none fits
  std::string picked_command;       // `ulr render` with the picked setting
};

BenchReport RunBench(const BenchOptions& options);
// Marks the results no other result beats on both ms per frame and PSNR.
void MarkParetoFront(std::vector<BenchResult>& results);
// The best PSNR within the budgets (0: unlimited); -1 when none fits.
int PickWithinBudget(const std::vector<BenchResult>& results, double budget_ms, double budget_mb);

std::string FormatBenchReport(const BenchReport& report);
std::string BenchReportJson(const BenchReport& report);
std::string BenchPlotSvg(const BenchReport& report);

}  // namespace ulr
