// Photos that agree in colour: a gain per photo (exposure, or a white balance per
// channel), fitted so that photos of the same surface agree in linear light.
//
// What is compared: two views close in angle, pixel for pixel over the surface both see
// (each pixel of one view where it sees the proxy, inside its mask, off the mask's edge
// and off depth steps, not clipped, found through the proxy in the other view and seen
// there alike). Per pixel the log ratio of the two colours; surface whose look does not
// change between the views (matte) piles up in one sharp peak at the ratio of the views'
// gains, while gloss spreads round it. The pair's ratio is that of the colours summed
// over the peak's pixels (a sum over thousands of the same points agrees however
// differently the views blur the texture; single pixels do not). The log of a pair's
// ratio is the difference of the views' log-gains: those are fitted (Ceres) under a
// Cauchy loss scaled from the residuals, so a pair whose surface differs anyway (a
// proxy error, an occlusion the proxy misses) is an outlier, not a gain. The gauge (a
// brighter surface and darker photos) is fixed by a mean log-gain of 0 over the views
// fitted.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/bundle/bundle.h"

namespace ulr {

// What a photo's appearance may do.
enum class AppearanceModel {
  kNone,          // the photos as taken
  kExposure,      // one gain per photo, R = G = B
  kWhiteBalance,  // a gain per photo and channel
};
const char* AppearanceModelName(AppearanceModel model);          // "none", "exposure", "white-balance"

struct AppearanceFitOptions {
  int max_image_size = 512;     // photos are compared at most this large (shrunk by area: sums keep)
  int edge_px = 2;              // pixels this close to the mask's edge or a depth step are not used
  double max_encoded = 0.99;    // a pixel with a channel this bright (sRGB-encoded) may be clipped
  double min_facing = 0.3;      // pixels seeing the surface more obliquely (cosine) are not used
  // Views are compared only this close in angle (seen from the scene's centre): gloss
  // and reflections, which change with the view, then change little.
  double max_pair_angle_deg = 40.0;
  double min_linear = 0.005;    // pixels darker than this (linear, mean of R, G, B) are mostly noise
  // Of a pair's pixels, those whose log ratio is within this of the peak are compared.
  double peak_half_width = 0.02;
  int min_pair_pixels = 200;    // pairs sharing fewer usable pixels are not compared
  void Check() const;           // throws ulr::Error naming the bad field
};

// Two views' colours over the surface both see.
struct ViewPairRatio {
  uint32_t a = 0, b = 0;  // blend views, a < b
  Eigen::Vector3d log_ratio = Eigen::Vector3d::Zero();  // log(sum of a's linear colour / sum of b's)
  uint32_t pixels = 0;    // compared (after the trim)
};

// Every pair of blend views close in angle (held-out views are never read). Needs a
// current GL context: the proxy is rasterized from each view, as the blend's pre-pass does.
std::vector<ViewPairRatio> MeasureViewPairs(const Bundle& bundle, const std::filesystem::path& directory,
                                            const AppearanceFitOptions& options);

struct AppearanceFit {
  AppearanceModel model = AppearanceModel::kNone;
  std::vector<Eigen::Vector3d> gains;  // per blend view, to multiply its photo by; geometric mean 1
  size_t views = 0;                    // views some pair compares (the others keep gain 1)
  size_t pairs = 0;                    // pairs of views compared
  double rms_before = 0.0;             // RMS log disagreement of the pairs, gains 1
  double rms_after = 0.0;              // ... with the fitted gains
  double loss_scale = 0.0;             // the Cauchy scale used, log units
  std::string Describe() const;
};

// Pairs of views a fit needs at least.
inline constexpr size_t kMinAppearancePairs = 20;

// Fits `model` to the pairs. Throws ulr::Error when fewer than kMinAppearancePairs are
// compared.
AppearanceFit FitAppearance(const std::vector<ViewPairRatio>& pairs, size_t view_count, AppearanceModel model);

}  // namespace ulr
