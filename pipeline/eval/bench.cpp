#include "pipeline/eval/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/paths.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/eval/reference_views.h"
#include "pipeline/eval/scoring.h"
#include "pipeline/progress.h"
#include "pipeline/show/render_command.h"
#include "render/context/headless_context.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// One axis at a time round the base setting, and the exact loop over every view that
// view selection is measured against.
std::vector<BenchSetting> SweepSettings(const BenchOptions& o, int base_texture) {
  const BenchSetting base{"base", o.blend, base_texture, o.load.view_stride, 1.0};
  std::vector<BenchSetting> settings = {base};
  BenchSetting every_view = base;
  every_view.label = "every view (no selection)";
  every_view.blend.selection_tile = 0;
  every_view.blend.max_dropped_weight = 0.0;
  settings.push_back(every_view);
  for (const double budget : o.budgets) {
    if (budget == o.blend.max_dropped_weight) continue;
    BenchSetting s = base;
    s.label = "budget " + Number(budget);
    s.blend.max_dropped_weight = budget;
    settings.push_back(s);
  }
  if (o.modes) {
    for (const BlendMode mode : {BlendMode::kImproved, BlendMode::kBuehler, BlendMode::kDiffuse}) {
      if (mode == o.blend.mode) continue;
      BenchSetting s = base;
      s.label = "mode " + BlendModeName(mode);
      s.blend.mode = mode;
      settings.push_back(s);
    }
  }
  // A scale or stride of 1 is the base itself: `--texture-scales 1` sweeps none.
  for (const double scale : o.texture_scales) {
    if (scale == 1.0) continue;
    BenchSetting s = base;
    s.texture_size = std::max(16, static_cast<int>(std::lround(base_texture * scale)));
    s.label = "texture " + std::to_string(s.texture_size) + " px";
    settings.push_back(s);
  }
  for (const double scale : o.output_scales) {
    if (scale == 1.0) continue;
    BenchSetting s = base;
    s.output_scale = scale;
    s.label = "output x" + Number(scale);
    settings.push_back(s);
  }
  for (const int stride : o.view_strides) {
    if (stride == 1) continue;
    BenchSetting s = base;
    s.view_stride = base.view_stride * stride;
    s.label = "1 view in " + std::to_string(s.view_stride);
    settings.push_back(s);
  }
  return settings;
}

PinholeCamera Scaled(const PinholeCamera& c, double scale) { return ScaledCamera(c, scale, 16); }


// Renders every reference view `repeats` times under one setting; scores the first.
void Measure(LumigraphRenderer& renderer, const std::vector<LoadedReference>& references,
             const BenchSetting& setting, int repeats, BenchResult& result) {
  double best_ms = 1e300, best_gpu = 0.0;
  for (int repeat = 0; repeat < repeats; ++repeat) {
    double ms = 0.0, gpu = 0.0, psnr = 0.0, matched = 0.0, ssim = 0.0, views_per_tile = 0.0;
    for (const LoadedReference& r : references) {
      const TimedRender drawn =
          RenderTimed(renderer, Scaled(r.camera.camera, setting.output_scale), r.camera.cam_from_local, setting.blend);
      ms += drawn.ms;
      gpu += drawn.gpu_ms;
      views_per_tile += renderer.LastSelectionStats().mean_views;
      if (repeat > 0) continue;
      const ImageScores scores = ScoreRender(r, drawn.linear_rgba);  // a smaller output shown upscaled
      psnr += scores.psnr_db;
      matched += ScoreMatchedRender(r, drawn.linear_rgba).psnr_db;
      ssim += scores.ssim;
    }
    const double n = static_cast<double>(references.size());
    if (repeat == 0) {
      result.psnr_db = psnr / n;
      result.psnr_matched_db = matched / n;
      result.ssim = ssim / n;
      result.views_per_tile = views_per_tile / n;
    }
    if (ms / n < best_ms) {
      best_ms = ms / n;
      best_gpu = gpu / n;
    }
  }
  result.ms_per_frame = best_ms;
  result.gpu_ms_per_frame = best_gpu;
}

void CheckBenchOutput(const fs::path& file, bool force, const char* what) {
  if (file.empty()) return;
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_regular_file(status)) ThrowIn(file, StrCat(what, " names something that is not a file"));
  if (!force) ThrowIn(file, StrCat("already exists; pass --force to replace an earlier ", what));
}

}  // namespace

void MarkParetoFront(std::vector<BenchResult>& results) {
  for (BenchResult& a : results) {
    a.pareto = true;
    for (const BenchResult& b : results) {
      const bool no_worse = b.ms_per_frame <= a.ms_per_frame && b.psnr_db >= a.psnr_db;
      const bool better = b.ms_per_frame < a.ms_per_frame || b.psnr_db > a.psnr_db;
      if (&a != &b && no_worse && better) {
        a.pareto = false;
        break;
      }
    }
  }
}

int PickWithinBudget(const std::vector<BenchResult>& results, double budget_ms, double budget_mb) {
  int best = -1;
  for (size_t i = 0; i < results.size(); ++i) {
    const BenchResult& r = results[i];
    if (budget_ms > 0.0 && r.ms_per_frame > budget_ms) continue;
    if (budget_mb > 0.0 && r.gpu_mib > budget_mb) continue;
    if (best < 0 || r.psnr_db > results[static_cast<size_t>(best)].psnr_db) best = static_cast<int>(i);
  }
  return best;
}

void BenchOptions::Check() const {
  if (bundle.empty()) throw Error("bench: a bundle is required");
  blend.Check();
  load.Check();
  if (repeats < 1 || repeats > 100) throw Error("--repeats: 1..100");
  if (!(budget_ms >= 0.0) || !(budget_mb >= 0.0)) throw Error("--budget-ms/--budget-mb: must be >= 0");
  for (const double b : budgets) {
    if (!(b >= 0.0 && b <= 0.5)) throw Error(StrCat("--budgets: each in [0, 0.5], not ", b));
  }
  for (const double s : texture_scales) {
    if (!(s > 0.0 && s <= 1.0)) throw Error(StrCat("--texture-scales: each in (0, 1], not ", s));
  }
  for (const double s : output_scales) {
    if (!(s > 0.0 && s <= 1.0)) throw Error(StrCat("--output-scales: each in (0, 1], not ", s));
  }
  for (const int s : view_strides) {
    if (s < 1 || s > 1000) throw Error(StrCat("--view-strides: each 1..1000, not ", s));
  }
}

BenchReport RunBench(const BenchOptions& options) {
  options.Check();
  ThrowIfMisplaced({{"--json", options.json}, {"--plot", options.plot}},
                   {{"the bundle", options.bundle}, {"the reference views", options.reference}});
  CheckBenchOutput(options.json, options.force, "--json");
  CheckBenchOutput(options.plot, options.force, "--plot");

  const Bundle bundle = ReadBundle(options.bundle);
  const std::vector<LoadedReference> references =
      LoadReferences(ReferenceViews(options.bundle, options.reference, bundle, nullptr));
  int largest_side = 16;
  for (const BundleView& v : bundle.views) largest_side = std::max({largest_side, v.camera.width, v.camera.height});
  const int base_texture = std::min(options.load.texture_size, largest_side);  // views are never upscaled
  const std::vector<BenchSetting> settings = SweepSettings(options, base_texture);

  // One renderer per texture size and view subset: what has to be loaded again.
  std::map<std::pair<int, int>, std::vector<size_t>> groups;
  for (size_t i = 0; i < settings.size(); ++i) groups[{settings[i].texture_size, settings[i].view_stride}].push_back(i);
  BenchReport report;
  report.output_width = references.front().camera.camera.width;
  report.output_height = references.front().camera.camera.height;
  report.results.resize(settings.size());
  HeadlessContext context;
  report.gl_description = context.Description();
  Progress progress("bench: settings", settings.size());
  LumigraphLoadOptions base_load = options.load;
  base_load.layer_cache = std::make_shared<ViewLayerCache>();  // a texture size's layers made once for every stride
  for (const auto& [key, members] : groups) {
    LumigraphLoadOptions load = base_load;
    load.texture_size = key.first;
    load.view_stride = key.second;
    LumigraphRenderer renderer(bundle, options.bundle, load);
    for (const size_t i : members) {
      BenchResult& result = report.results[i];
      result.setting = settings[i];
      result.texture_size = renderer.texture_size();
      result.views = (bundle.views.size() + static_cast<size_t>(key.second) - 1) / static_cast<size_t>(key.second);
      result.gpu_mib = renderer.gpu_memory().total_bytes() / (1024.0 * 1024.0);
      // An untimed frame first: the driver compiles and uploads what a setting needs.
      renderer.Draw(Scaled(references.front().camera.camera, settings[i].output_scale),
                    references.front().camera.cam_from_local, settings[i].blend);
      renderer.ReadBack();
      Measure(renderer, references, settings[i], options.repeats, result);
      progress.Advance();
    }
  }
  MarkParetoFront(report.results);
  if (options.budget_ms > 0.0 || options.budget_mb > 0.0) {
    report.picked = PickWithinBudget(report.results, options.budget_ms, options.budget_mb);
    if (report.picked >= 0) {
      const BenchResult& r = report.results[static_cast<size_t>(report.picked)];
      LumigraphLoadOptions load = options.load;
      load.texture_size = r.setting.texture_size;
      load.view_stride = r.setting.view_stride;
      // Every setting measured, the base's included, so that the command renders what was.
      report.picked_command = StrCat(
          "ulr render ", options.bundle.string(), " OUT", BlendCommandLine(r.setting.blend, load), " --width ",
          std::max(16, static_cast<int>(std::lround(report.output_width * r.setting.output_scale))), " --height ",
          std::max(16, static_cast<int>(std::lround(report.output_height * r.setting.output_scale))));
    }
  }
  if (!options.json.empty()) WriteFileAtomically(options.json, BenchReportJson(report) + "\n");
  if (!options.plot.empty()) WriteFileAtomically(options.plot, BenchPlotSvg(report));
  return report;
}

std::string FormatBenchReport(const BenchReport& report) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out << "output " << report.output_width << "x" << report.output_height << "; " << report.gl_description << "\n";
  out << "  front  ms/frame   GPU ms   PSNR dB  matched   SSIM    GPU MiB  views/tile  setting\n";
  for (const BenchResult& r : report.results) {
    out << "  " << (r.pareto ? "  *  " : "     ");
    out.precision(1);
    out << std::setw(9) << r.ms_per_frame << std::setw(9) << r.gpu_ms_per_frame;
    out.precision(2);
    out << std::setw(10) << r.psnr_db << std::setw(9) << r.psnr_matched_db;
    out.precision(4);
    out << std::setw(8) << r.ssim;
    out.precision(1);
    out << std::setw(10) << r.gpu_mib << std::setw(11) << r.views_per_tile << "  " << r.setting.label << " ("
        << r.views << " views, " << r.texture_size << " px)\n";
  }
  out << "(* the Pareto front: no other setting is both faster and better)\n";
  if (report.picked >= 0) {
    out << "best within the budget: " << report.results[static_cast<size_t>(report.picked)].setting.label << "\n  "
        << report.picked_command << "\n";
  }
  return out.str();
}

std::string BenchReportJson(const BenchReport& report) {
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const BenchResult& r : report.results) {
    const BlendSettings& b = r.setting.blend;
    results.push_back({{"label", r.setting.label},
                       {"mode", BlendModeName(b.mode)},
                       {"max_dropped_weight", b.max_dropped_weight},
                       {"selection_tile", b.selection_tile},
                       {"texture_size", r.texture_size},
                       {"view_stride", r.setting.view_stride},
                       {"views", r.views},
                       {"output_scale", r.setting.output_scale},
                       {"ms_per_frame", r.ms_per_frame},
                       {"gpu_ms_per_frame", r.gpu_ms_per_frame},
                       {"psnr_db", r.psnr_db},
                       {"psnr_matched_db", r.psnr_matched_db},
                       {"ssim", r.ssim},
                       {"gpu_mib", r.gpu_mib},
                       {"views_per_tile", r.views_per_tile},
                       {"pareto", r.pareto}});
  }
  nlohmann::ordered_json json{{"bench", 1},
                              {"output_width", report.output_width},
                              {"output_height", report.output_height},
                              {"opengl", report.gl_description},
                              {"results", results}};
  if (report.picked >= 0) {
    json["picked"] = report.picked;
    json["picked_command"] = report.picked_command;
  }
  return json.dump(2);
}

std::string BenchPlotSvg(const BenchReport& report) {
  // ms per frame on a log axis (settings span orders of magnitude), PSNR linear.
  constexpr double kWidth = 720, kHeight = 480, kLeft = 70, kRight = 230, kTop = 30, kBottom = 60;
  double ms_lo = 1e300, ms_hi = 0, db_lo = 1e300, db_hi = -1e300;
  for (const BenchResult& r : report.results) {
    ms_lo = std::min(ms_lo, r.ms_per_frame);
    ms_hi = std::max(ms_hi, r.ms_per_frame);
    db_lo = std::min(db_lo, r.psnr_db);
    db_hi = std::max(db_hi, r.psnr_db);
  }
  const double lx0 = std::log10(std::max(ms_lo, 1e-3)) - 0.05, lx1 = std::log10(std::max(ms_hi, 1e-3)) + 0.05;
  const double y0 = db_lo - 0.5, y1 = db_hi + 0.5;
  const auto px = [&](double ms) {
    return kLeft + (std::log10(std::max(ms, 1e-3)) - lx0) / std::max(lx1 - lx0, 1e-9) * (kWidth - kLeft - kRight);
  };
  const auto py = [&](double db) { return kTop + (y1 - db) / std::max(y1 - y0, 1e-9) * (kHeight - kTop - kBottom); };
  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << kLeft << "\" y=\"18\" font-size=\"13\">ulr bench: held-out PSNR against ms per frame ("
      << report.output_width << "x" << report.output_height << ")</text>\n";
  const double ax_right = kWidth - kRight, ax_bottom = kHeight - kBottom;
  svg << "<line x1=\"" << kLeft << "\" y1=\"" << ax_bottom << "\" x2=\"" << ax_right << "\" y2=\"" << ax_bottom
      << "\" stroke=\"black\"/>\n<line x1=\"" << kLeft << "\" y1=\"" << kTop << "\" x2=\"" << kLeft << "\" y2=\""
      << ax_bottom << "\" stroke=\"black\"/>\n";
  for (int e = static_cast<int>(std::floor(lx0)); e <= static_cast<int>(std::ceil(lx1)); ++e) {
    for (const int m : {1, 2, 5}) {
      const double ms = m * std::pow(10.0, e);
      if (std::log10(ms) < lx0 || std::log10(ms) > lx1) continue;
      svg << "<line x1=\"" << px(ms) << "\" y1=\"" << ax_bottom << "\" x2=\"" << px(ms) << "\" y2=\"" << ax_bottom + 5
          << "\" stroke=\"black\"/><text x=\"" << px(ms) << "\" y=\"" << ax_bottom + 18 << "\" text-anchor=\"middle\">"
          << Number(ms) << "</text>\n";
    }
  }
  for (double db = std::ceil(y0); db <= y1; db += std::max(1.0, std::round((y1 - y0) / 8))) {
    svg << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << py(db) << "\" x2=\"" << kLeft << "\" y2=\"" << py(db)
        << "\" stroke=\"black\"/><text x=\"" << kLeft - 8 << "\" y=\"" << py(db) + 4 << "\" text-anchor=\"end\">" << db
        << "</text>\n";
  }
  svg << "<text x=\"" << (kLeft + ax_right) / 2 << "\" y=\"" << kHeight - 20
      << "\" text-anchor=\"middle\">ms per frame (log)</text>\n<text x=\"16\" y=\"" << (kTop + ax_bottom) / 2
      << "\" transform=\"rotate(-90 16 " << (kTop + ax_bottom) / 2 << ")\" text-anchor=\"middle\">PSNR dB</text>\n";
  // The front as a step line, fastest first.
  std::vector<const BenchResult*> front;
  for (const BenchResult& r : report.results) {
    if (r.pareto) front.push_back(&r);
  }
  std::sort(front.begin(), front.end(), [](const BenchResult* a, const BenchResult* b) { return a->ms_per_frame < b->ms_per_frame; });
  svg << "<polyline class=\"pareto\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" points=\"";
  for (const BenchResult* r : front) svg << px(r->ms_per_frame) << "," << py(r->psnr_db) << " ";
  svg << "\"/>\n";
  const auto colour = [](BlendMode m) {
    return m == BlendMode::kImproved ? "#1f77b4" : m == BlendMode::kBuehler ? "#2ca02c" : "#9467bd";
  };
  int legend = 0;
  for (const BenchResult& r : report.results) {
    svg << "<circle class=\"setting\" cx=\"" << px(r.ms_per_frame) << "\" cy=\"" << py(r.psnr_db) << "\" r=\""
        << (r.pareto ? 5 : 3.5) << "\" fill=\"" << colour(r.setting.blend.mode) << "\" stroke=\""
        << (r.pareto ? "#d62728" : "none") << "\" stroke-width=\"2\"><title>" << r.setting.label << ": "
        << r.ms_per_frame << " ms, " << r.psnr_db << " dB</title></circle>\n";
    if (r.pareto) {
      svg << "<text x=\"" << ax_right + 12 << "\" y=\"" << kTop + 14 * legend++ << "\">" << r.setting.label << " ("
          << r.ms_per_frame << " ms, " << r.psnr_db << " dB)</text>\n";
    }
  }
  svg << "<text x=\"" << ax_right + 12 << "\" y=\"" << kTop + 14 * legend + 10
      << "\" fill=\"#d62728\">red: the Pareto front</text>\n</svg>\n";
  return svg.str();
}

}  // namespace ulr
