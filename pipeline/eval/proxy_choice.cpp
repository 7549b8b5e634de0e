#include "pipeline/eval/proxy_choice.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "io/bundle/bundle.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/image/image.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/eval/scoring.h"
#include "pipeline/progress.h"
#include "pipeline/provenance.h"
#include "render/context/headless_context.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {
namespace fs = std::filesystem;
// A left-out view as a reference at the size it is rendered (camera and images scaled),
// read and checked as every reference is.
LoadedReference ReadLeftOut(const BundleView& view, const fs::path& directory, int render_size) {
  LoadedReference out = std::move(LoadReferences({{{view.name, view.camera, view.cam_from_local},
                                                    directory / view.image,
                                                    view.mask.empty() ? fs::path() : directory / view.mask}})
                                       .front());
  const int longest = std::max(view.camera.width, view.camera.height);
  if (longest <= render_size) return out;
  out.camera.camera = ScaledCamera(view.camera, static_cast<double>(render_size) / longest);
  out.image = ResizeImage(out.image, out.camera.camera.width, out.camera.camera.height);
  if (!out.mask.empty()) out.mask = ResizeImage(out.mask, out.camera.camera.width, out.camera.camera.height);
  return out;
}

namespace {

std::string Percent(double share) { return StrCat(Fixed(100.0 * share, 1), "%"); }

}  // namespace

void ProxyChoiceOptions::Check() const {
  if (every < 2) throw Error("proxy choice: every must be at least 2");
  if (max_views < 1) throw Error("proxy choice: max_views must be at least 1");
  if (texture_size < 16) throw Error("proxy choice: texture_size must be at least 16");
  if (render_size < 16) throw Error("proxy choice: render_size must be at least 16");
  if (!(margin_db >= 0 && std::isfinite(margin_db))) throw Error("proxy choice: margin_db must be >= 0");
}

std::string ProxyChoice::Describe() const {
  if (scores.empty()) return "no candidates";
  const Score& best = scores[chosen];
  std::string text = StrCat(best.name, ", by ", views, " of its own photos left out: ", Fixed(best.mean_psnr_db, 2),
                            " dB (covered ", Percent(best.min_coverage), ") against");
  bool first = true;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (i == chosen) continue;
    text += StrCat(first ? " " : ", ", scores[i].name, " ", Fixed(scores[i].mean_psnr_db, 2), " dB (",
                   Percent(scores[i].min_coverage), ")");
    first = false;
  }
  return text + StrCat(", ", Fixed(seconds, 1), " s");
}

Bundle WithoutLeftOutViews(const Bundle& bundle, const std::vector<size_t>& left_out) {
  Bundle blend = bundle;
  blend.views.clear();
  blend.heldout_views.clear();
  for (size_t i = 0, next = 0; i < bundle.views.size(); ++i) {
    if (next < left_out.size() && left_out[next] == i) {
      ++next;
    } else {
      blend.views.push_back(bundle.views[i]);
    }
  }
  return blend;
}

std::vector<size_t> LeftOutViews(size_t blend_views, const ProxyChoiceOptions& options) {
  options.Check();
  const size_t every = static_cast<size_t>(options.every);
  if (blend_views < 2 * every) return {};
  const size_t count = std::min<size_t>(options.max_views, blend_views / every);
  std::vector<size_t> chosen;
  // Evenly over the capture's order, half a step in: photos are usually taken in rings,
  // so a stride samples every ring.
  for (size_t i = 0; i < count; ++i) chosen.push_back((2 * i + 1) * blend_views / (2 * count));
  return chosen;
}

ProxyChoice ChooseProxyBySourcePhotos(const Bundle& bundle, const fs::path& directory,
                                      const std::vector<ProxyCandidate>& candidates,
                                      const ProxyChoiceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (candidates.empty()) throw Error("proxy choice: no candidate meshes");
  const std::vector<size_t> left_out = LeftOutViews(bundle.views.size(), options);
  if (left_out.empty()) {
    throw Error(StrCat("proxy choice: ", bundle.views.size(), " views are too few to leave every ", options.every,
                       "th out"));
  }
  // The blend set without the left-out views; the bundle's own held-out views stay out.
  Bundle blend = WithoutLeftOutViews(bundle, left_out);
  std::vector<LoadedReference> photos;
  for (const size_t i : left_out) photos.push_back(ReadLeftOut(bundle.views[i], directory, options.render_size));
  HeadlessContext context;
  LumigraphLoadOptions load;
  load.texture_size = options.texture_size;
  const BlendSettings settings;  // what `ulr render` and `ulr eval` draw by default
  ProxyChoice choice;
  choice.views = static_cast<int>(photos.size());
  Progress progress("proxy choice: views", candidates.size() * photos.size());
  for (const ProxyCandidate& candidate : candidates) {
    if (candidate.mesh == nullptr) throw Error(StrCat("proxy choice: candidate ", candidate.name, " has no mesh"));
  }
  // The photos loaded once; each candidate brings its own depth maps.
  blend.mesh = *candidates.front().mesh;
  LumigraphRenderer renderer(blend, directory, load);
  for (const ProxyCandidate& candidate : candidates) {
    if (&candidate != &candidates.front()) renderer.ReplaceProxy(*candidate.mesh);
    ProxyChoice::Score score{candidate.name};
    for (const LoadedReference& p : photos) {
      const Image rgba = renderer.Render(p.camera.camera, p.camera.cam_from_local, settings);
      score.mean_psnr_db += PsnrOfRender(p, rgba) / static_cast<double>(photos.size());
      if (!p.mask.empty()) score.min_coverage = std::min(score.min_coverage, MaskCoverage(rgba, p.mask));
      progress.Advance();
    }
    choice.scores.push_back(score);
  }
  for (size_t i = 1; i < choice.scores.size(); ++i) {
    if (choice.scores[i].mean_psnr_db > choice.scores[choice.chosen].mean_psnr_db + options.margin_db) choice.chosen = i;
  }
  choice.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return choice;
}

std::string KeepTheProxyThePhotosPrefer(const fs::path& directory, const std::string& written,
                                        ProxyAlternative alternative, std::string& route,
                                        const ProxyChoiceOptions& options) {
  Bundle bundle = ReadBundle(directory);
  for (Eigen::Vector3d& v : alternative.mesh.vertices) v -= bundle.origin;  // into the bundle's local frame
  std::string described;
  bool replace = false;
  try {
    const ProxyChoice choice = ChooseProxyBySourcePhotos(
        bundle, directory, {{written, &bundle.mesh}, {alternative.name, &alternative.mesh}}, options);
    replace = choice.chosen == 1;
    described = choice.Describe();
  } catch (const Error& e) {
    described = StrCat(written, " (the photos could not choose: ", e.what(), ")");
  }
  if (replace) {
    bundle.mesh = std::move(alternative.mesh);
    // The origin and the scene's centre stay (any point near the object re-centres as
    // well); the scene's sphere about that centre is the new mesh's.
    double radius = 0.0;
    for (const Eigen::Vector3d& v : bundle.mesh.vertices) radius = std::max(radius, (v - bundle.scene.center).norm());
    if (radius > 0.0) bundle.scene.radius = radius;
    route = std::move(alternative.route);
    RecordOption(bundle.provenance, "proxy", route);
  }
  RecordOption(bundle.provenance, "surface_choice", described);
  WriteBundle(bundle, directory);
  return described;
}

}  // namespace ulr
