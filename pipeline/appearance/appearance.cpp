#include "pipeline/appearance/appearance.h"

#include <chrono>
#include <cmath>

#include "io/core/error.h"
#include "io/core/format.h"
#include "pipeline/eval/scoring.h"
#include "pipeline/progress.h"
#include "pipeline/provenance.h"
#include "render/context/headless_context.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {
namespace fs = std::filesystem;

const char* AppearanceChoiceName(AppearanceChoice choice) {
  switch (choice) {
    case AppearanceChoice::kNone: return "none";
    case AppearanceChoice::kExposure: return "exposure";
    case AppearanceChoice::kWhiteBalance: return "white-balance";
    case AppearanceChoice::kAuto: break;
  }
  return "auto";
}

AppearanceChoice ParseAppearanceChoice(const std::string& name) {
  for (const AppearanceChoice c : {AppearanceChoice::kNone, AppearanceChoice::kExposure,
                                   AppearanceChoice::kWhiteBalance, AppearanceChoice::kAuto}) {
    if (name == AppearanceChoiceName(c)) return c;
  }
  throw Error(StrCat("--appearance: unknown model '", name, "' (none, exposure, white-balance or auto)"));
}

void AppearanceOptions::Check() const {
  fit.Check();
  scoring.Check();
  if (!(tolerance_db >= 0.0 && std::isfinite(tolerance_db))) throw Error("appearance: tolerance_db must be >= 0");
}

void AppearanceCommandOptions::Check() const {
  if (bundle.empty()) throw Error("appearance: no bundle given");
  appearance.Check();
}

namespace {

AppearanceModel ModelOf(AppearanceChoice choice) {
  switch (choice) {
    case AppearanceChoice::kExposure: return AppearanceModel::kExposure;
    case AppearanceChoice::kWhiteBalance: return AppearanceModel::kWhiteBalance;
    default: return AppearanceModel::kNone;
  }
}

// The matched PSNR of each fit's gains over the left-out views, rendered from the rest.
std::vector<double> ScoreFitsOnLeftOutViews(const Bundle& bundle, const fs::path& directory,
                                            const std::vector<AppearanceFit>& fits,
                                            const std::vector<size_t>& left_out, const ProxyChoiceOptions& scoring) {
  std::vector<LoadedReference> references;
  for (const size_t i : left_out) references.push_back(ReadLeftOut(bundle.views[i], directory, scoring.render_size));
  LumigraphLoadOptions load;
  load.texture_size = scoring.texture_size;
  const BlendSettings settings;  // what `ulr render` and `ulr eval` draw by default
  std::vector<double> scores;
  Progress progress("appearance: scoring models", fits.size() * references.size());
  for (const AppearanceFit& fit : fits) {
    Bundle gained = bundle;
    for (size_t i = 0; i < gained.views.size(); ++i) gained.views[i].gain = fit.gains[i];
    LumigraphRenderer renderer(WithoutLeftOutViews(gained, left_out), directory, load);
    double sum = 0.0;
    for (const LoadedReference& r : references) {
      sum += ScoreMatchedRender(r, renderer.Render(r.camera.camera, r.camera.cam_from_local, settings)).psnr_db;
      progress.Advance();
    }
    scores.push_back(sum / static_cast<double>(references.size()));
  }
  return scores;
}

}  // namespace

AppearanceResult FitBundleAppearance(const Bundle& bundle, const fs::path& directory,
                                     const AppearanceOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  AppearanceResult result;
  result.fit.gains.assign(bundle.views.size(), Eigen::Vector3d::Ones());
  if (options.choice != AppearanceChoice::kNone) {
    HeadlessContext context;
    const std::vector<ViewPairRatio> pairs = MeasureViewPairs(bundle, directory, options.fit);
    if (options.choice != AppearanceChoice::kAuto) {
      result.fit = FitAppearance(pairs, bundle.views.size(), ModelOf(options.choice));
    } else {
      result.pairs = pairs.size();
      const std::vector<size_t> left_out = LeftOutViews(bundle.views.size(), options.scoring);
      result.left_out_views = static_cast<int>(left_out.size());
      if (pairs.size() < kMinAppearancePairs) {
        result.why_none = StrCat("only ", pairs.size(), " pairs of photos close in angle see enough of the proxy "
                                 "alike (a fit needs ", kMinAppearancePairs, ")");
      } else if (left_out.empty()) {
        result.why_none = StrCat(bundle.views.size(), " views are too few to leave any out and compare the models");
      } else {
        std::vector<AppearanceFit> fits;
        for (const AppearanceModel m : {AppearanceModel::kNone, AppearanceModel::kExposure, AppearanceModel::kWhiteBalance}) {
          fits.push_back(FitAppearance(pairs, bundle.views.size(), m));
        }
        const std::vector<double> scores = ScoreFitsOnLeftOutViews(bundle, directory, fits, left_out, options.scoring);
        double best = scores.front();
        for (const double s : scores) best = std::max(best, s);
        size_t chosen = 0;
        while (scores[chosen] < best - options.tolerance_db) ++chosen;
        for (size_t k = 0; k < fits.size(); ++k) {
          result.candidates.push_back({fits[k].model, fits[k].rms_after, scores[k]});
        }
        result.fit = fits[chosen];
      }
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

bool ApplyAppearance(const AppearanceResult& result, Bundle& bundle) {
  if (result.fit.gains.size() != bundle.views.size()) {
    throw Error(StrCat("appearance: ", result.fit.gains.size(), " gains for ", bundle.views.size(), " views"));
  }
  bool changed = false;
  for (size_t i = 0; i < bundle.views.size(); ++i) {
    changed |= bundle.views[i].gain != result.fit.gains[i];
    bundle.views[i].gain = result.fit.gains[i];
  }
  return changed;
}

std::string AppearanceResult::Describe() const {
  if (!why_none.empty()) return StrCat("none (auto: ", why_none, ")");
  std::string out = fit.Describe();
  if (!candidates.empty()) {
    out += StrCat("; auto: the simplest within the tolerance of the best, rendering ", left_out_views,
                  " left-out blend views (appearance-matched PSNR):");
    for (const Candidate& c : candidates) {
      out += StrCat(" ", AppearanceModelName(c.model), " ", Fixed(c.matched_psnr_db, 3), " dB (",
                    Fixed(100.0 * c.rms_after, 2), "%)");
    }
  }
  return out;
}

AppearanceStage AdjustBundleAppearance(const fs::path& directory, const AppearanceOptions& options, bool write) {
  AppearanceStage stage;
  Bundle bundle = ReadBundle(directory);
  stage.result = FitBundleAppearance(bundle, directory, options);
  if (ApplyAppearance(stage.result, bundle) && write) {
    RecordOption(bundle.provenance, "appearance", stage.result.Describe());
    WriteBundleJson(bundle, directory);
    stage.rewritten = true;
  }
  return stage;
}

AppearanceSummary RunAppearance(const AppearanceCommandOptions& options) {
  options.Check();
  AppearanceStage stage = AdjustBundleAppearance(options.bundle, options.appearance, !options.dry_run);
  return {options.bundle, std::move(stage.result), stage.rewritten};
}

std::string FormatAppearanceSummary(const AppearanceSummary& s) {
  return StrCat("appearance of ", s.bundle.string(), ": ", s.result.Describe(), " in ", Fixed(s.result.seconds, 1),
                " s\n", s.rewritten ? "rewrote " : "left unchanged: ", (s.bundle / kBundleFileName).string(), "\n");
}

}  // namespace ulr
