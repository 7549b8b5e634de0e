// How many SIFT features a photo gets, from its size. COLMAP's defaults (peak threshold
// 0.02/3, 8192 features) suit photos of a few megapixels; a 320x240 photo gives too few
// features at that threshold, a 45 MP one far more than matching can afford (matching
// costs pairs x features^2). So SIFT runs on the photo downscaled to a working size (the
// keypoints come back in full-resolution pixels: the poses and the bundle use the
// originals), with a threshold that falls from COLMAP's default to 0.002 only where the
// working image is small, and a feature cap that grows with its area.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ulr {

// The working long side used unless asked otherwise (`--working-size`): SIFT keypoints
// at 2000 px locate a 24-45 MP photo's pose to well under a pixel of the working image.
inline constexpr int kDefaultWorkingSize = 2000;

struct FeatureBudget {
  int working_size = 0;        // long side SIFT sees (SiftExtraction.max_image_size)
  double peak_threshold = 0;   // SiftExtraction.peak_threshold
  int max_features = 0;        // SiftExtraction.max_num_features

  // feature_extractor's options for this budget.
  std::vector<std::string> ColmapArgs() const;
  // "SIFT at 2000 px (peak threshold 0.0067, at most 8192 features)".
  std::string Describe() const;
};

// The budget for photos whose long side is `long_side` px, SIFT at most at
// `max_working_size` px (0: kDefaultWorkingSize).
FeatureBudget FeatureBudgetFor(int long_side, int max_working_size);

// Size says what a photo can hold, not what it shows: a smooth, low-contrast object (a
// glazed pot, a synthetic scene) gives a few hundred features at 2000 px where a
// textured one gives thousands. When the median photo of a group found fewer than a
// quarter of the cap, the budget to try next: the peak threshold halved, not below the
// small-photo threshold 0.002. nullopt when it found enough or is at that floor.
std::optional<FeatureBudget> LowerThresholdIfStarved(const FeatureBudget& budget, int median_features);

}  // namespace ulr
