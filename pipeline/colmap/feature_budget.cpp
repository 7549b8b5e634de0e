#include "pipeline/colmap/feature_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/core/error.h"

namespace ulr {
namespace {

// COLMAP 3.8's default peak threshold (0.02 / octave resolution 3) and feature cap.
constexpr double kColmapPeakThreshold = 0.02 / 3.0;
constexpr int kColmapMaxFeatures = 8192;
// Below this long side the default threshold finds a few hundred features or fewer
// (a 320x240 synthetic photo: about 730 at 0.002): the small-photo threshold.
constexpr double kSmallPhotoPeakThreshold = 0.002;
constexpr int kSmallPhoto = 640;
// From here up COLMAP's default threshold gives thousands of features.
constexpr int kLargePhoto = 1600;
// Fewer features than this and small photos stop registering; 8192 only at 2000 px.
constexpr int kMinFeatures = 2048;

}  // namespace

FeatureBudget FeatureBudgetFor(int long_side, int max_working_size) {
  if (long_side <= 0) throw Error(StrCat("feature budget: photo size ", long_side, " px"));
  if (max_working_size < 0) throw Error("--working-size: must be >= 0");
  FeatureBudget b;
  b.working_size = std::min(long_side, max_working_size > 0 ? max_working_size : kDefaultWorkingSize);
  // Log-linear between the small-photo threshold and COLMAP's: the contrast of a corner
  // falls as the photo shrinks and more of it is averaged into one pixel.
  const double t = std::clamp(std::log(static_cast<double>(b.working_size) / kSmallPhoto) /
                                  std::log(static_cast<double>(kLargePhoto) / kSmallPhoto),
                              0.0, 1.0);
  b.peak_threshold = kSmallPhotoPeakThreshold * std::pow(kColmapPeakThreshold / kSmallPhotoPeakThreshold, t);
  const double area_ratio = std::pow(b.working_size / static_cast<double>(kDefaultWorkingSize), 2.0);
  b.max_features = std::clamp(static_cast<int>(std::lround(kColmapMaxFeatures * area_ratio)), kMinFeatures,
                              kColmapMaxFeatures);
  return b;
}

std::optional<FeatureBudget> LowerThresholdIfStarved(const FeatureBudget& budget, int median_features) {
  // 1e-9: thresholds are compared after halving, not as exact binary fractions.
  if (4 * median_features >= budget.max_features || budget.peak_threshold <= kSmallPhotoPeakThreshold + 1e-9) {
    return std::nullopt;
  }
  FeatureBudget lower = budget;
  lower.peak_threshold = std::max(kSmallPhotoPeakThreshold, 0.5 * budget.peak_threshold);
  return lower;
}

std::vector<std::string> FeatureBudget::ColmapArgs() const {
  char threshold[32];
  std::snprintf(threshold, sizeof threshold, "%.6g", peak_threshold);
  return {"--SiftExtraction.max_image_size", std::to_string(working_size), "--SiftExtraction.peak_threshold",
          threshold, "--SiftExtraction.max_num_features", std::to_string(max_features)};
}

std::string FeatureBudget::Describe() const {
  char threshold[32];
  std::snprintf(threshold, sizeof threshold, "%.2g", peak_threshold);
  return StrCat("SIFT at ", working_size, " px (peak threshold ", threshold, ", at most ", max_features,
                " features)");
}

}  // namespace ulr
