// The appearance stage: which photo gains a bundle needs and what they are, and
// `ulr appearance BUNDLE`, which fits an existing bundle and rewrites its bundle.json
// alone (the photos are never touched).
//
// `auto` models only what the scene needs: it fits exposure and white balance, renders
// some of the bundle's own blend views from the others under each (none, exposure,
// white balance) and keeps the simplest whose appearance-matched PSNR there is within a
// tolerance of the best. The matched score fits each left-out photo's own gain, so a
// left-out photo's exposure does not decide the choice; only whether the other photos,
// blended, agree. The bundle's held-out views are never looked at.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/bundle/bundle.h"
#include "pipeline/appearance/appearance_fit.h"
#include "pipeline/eval/proxy_choice.h"

namespace ulr {

enum class AppearanceChoice { kNone, kExposure, kWhiteBalance, kAuto };
const char* AppearanceChoiceName(AppearanceChoice choice);          // "none", "exposure", "white-balance", "auto"
AppearanceChoice ParseAppearanceChoice(const std::string& name);   // throws ulr::Error naming the choices

struct AppearanceOptions {
  AppearanceChoice choice = AppearanceChoice::kAuto;
  AppearanceFitOptions fit;  // how photos are compared (the model is the choice's; auto: each in turn)
  // auto: keep the simplest model whose left-out matched PSNR is within this of the best.
  double tolerance_db = 0.05;
  // Which blend views auto leaves out, and at what sizes they and the others are drawn:
  // the proxy choice's. Smaller, a jittered glossy scene's gain from the right model
  // nears the tolerance (docs/benchmarks.md, "Photos that agree in colour").
  ProxyChoiceOptions scoring;
  void Check() const;          // throws ulr::Error naming the bad field
};

struct AppearanceResult {
  AppearanceFit fit;  // of the model chosen (its gains are the bundle's new ones)
  struct Candidate {
    AppearanceModel model = AppearanceModel::kNone;
    double rms_after = 0.0;       // the pairs' RMS log disagreement under its gains
    double matched_psnr_db = 0.0; // over the left-out views
  };
  std::vector<Candidate> candidates;  // auto only, simplest first
  int left_out_views = 0;             // auto only
  size_t pairs = 0;                   // pairs of views compared
  std::string why_none;               // auto: why nothing could be fitted or scored (else empty)
  double seconds = 0.0;
  // e.g. "white-balance (auto: within 0.05 dB of the best over 8 left-out views: none
  // 23.10 dB, exposure 23.60 dB, white-balance 23.71 dB); gains R 0.91..1.12, ..."
  std::string Describe() const;
};

// Fits the bundle's photos as they are (any gains it holds are replaced, not added to).
// Renders through a headless GL context of its own. Throws ulr::Error when the photos
// cannot be compared (too few pairs) or read.
AppearanceResult FitBundleAppearance(const Bundle& bundle, const std::filesystem::path& directory,
                                     const AppearanceOptions& options);

// The bundle's views with the result's gains; true if any view's gain changed.
bool ApplyAppearance(const AppearanceResult& result, Bundle& bundle);

// The stage as reconstruct and the imports run it, and `ulr appearance`: fits the
// bundle in `directory` and, if `write`, rewrites its bundle.json where a gain changes
// (an unchanged bundle is left byte for byte).
struct AppearanceStage {
  AppearanceResult result;
  bool rewritten = false;
};
AppearanceStage AdjustBundleAppearance(const std::filesystem::path& directory, const AppearanceOptions& options,
                                       bool write = true);

// `ulr appearance BUNDLE [--appearance MODEL]`.
struct AppearanceCommandOptions {
  std::filesystem::path bundle;  // bundle directory, rewritten in place (bundle.json only)
  AppearanceOptions appearance;
  bool dry_run = false;          // fit and report, write nothing
  void Check() const;
};

struct AppearanceSummary {
  std::filesystem::path bundle;
  AppearanceResult result;
  bool rewritten = false;  // false: the gains were already these (or a dry run)
};

AppearanceSummary RunAppearance(const AppearanceCommandOptions& options);
std::string FormatAppearanceSummary(const AppearanceSummary& summary);

}  // namespace ulr
