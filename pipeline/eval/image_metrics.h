// Image quality inside a mask: PSNR and SSIM (Wang et al. 2004), on sRGB-encoded
// values in [0, 1] (as the images are stored and seen).
#pragma once

#include <Eigen/Core>

#include "io/image/image.h"

namespace ulr {

struct ImageScores {
  double psnr_db;       // 10 log10(1 / MSE); capped at 100 dB for identical images
  double ssim;          // mean SSIM over the mask, averaged over RGB
  double mask_fraction; // share of pixels scored
};

// `mask` may be empty (score everything); otherwise single channel, > 0.5 = scored.
// Throws ulr::Error for different sizes or an empty mask.
ImageScores ScoreImage(const Image& reference, const Image& test, const Image& mask);
// The PSNR that does not charge the reference photo's own exposure and white balance to
// the render: a gain per channel in linear light, fitted (least squares) on one half of
// the mask's pixels and scored on the other, the halves the two colours of a checkerboard
// of 16 px blocks, so that the fit never sees a pixel it is scored on. `gain` multiplies
// the render. Throws as ScoreImage does, and when either half is empty.
struct MatchedScore {
  double psnr_db = 0.0;
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();
};
MatchedScore ScoreMatched(const Image& reference, const Image& test, const Image& mask);

// ScoreImage's PSNR alone (the SSIM costs most of its time), for choices made by PSNR.
double PsnrInMask(const Image& reference, const Image& test, const Image& mask);

// Share of the mask's object pixels (> 0.5) that the render covers (alpha >= 0.5): how
// much of the object the proxy mesh reaches at this view. 1 for a mask with no object.
// Throws ulr::Error for different sizes.
double MaskCoverage(const Image& rgba, const Image& mask);

// A false-colour map of |reference - test| (mean over RGB), full scale at `full_scale`.
Image ErrorHeatMap(const Image& reference, const Image& test, double full_scale = 0.25);

// Images side by side (same height), for "reference | render | error" pictures.
Image SideBySide(const std::vector<const Image*>& images);

}  // namespace ulr
