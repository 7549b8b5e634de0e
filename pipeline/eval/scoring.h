// Renders scored against reference photos, the one way eval, bench and export-web score:
// the references loaded (and checked) once, each render encoded to sRGB, shown at the
// reference's size, and scored inside the reference's mask.
#pragma once

#include <vector>

#include "io/image/image.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/eval/reference_views.h"
#include "render/lumigraph/lumigraph_renderer.h"

namespace ulr {

// A reference view in memory: its camera, its photo (sRGB) and its mask.
struct LoadedReference {
  NamedCamera camera;
  Image image;  // sRGB
  Image mask;   // empty: none
};

// Reads each view's photo and mask. Throws ulr::Error naming the file whose size
// disagrees with its camera or its photo.
std::vector<LoadedReference> LoadReferences(const std::vector<ReferenceView>& views);

// A render (linear RGBA, as LumigraphRenderer gives it) scored against a reference:
// encoded to sRGB, upscaled to the reference's size where it was drawn smaller (scored as
// a viewer would see it), compared inside the mask.
ImageScores ScoreRender(const LoadedReference& reference, const Image& linear_rgba);
// The PSNR with the reference's own exposure and white balance matched (ScoreMatched), the
// render shown as ScoreRender shows it.
MatchedScore ScoreMatchedRender(const LoadedReference& reference, const Image& linear_rgba);
// Its PSNR alone, for choices made by PSNR (the SSIM costs most of ScoreRender's time).
double PsnrOfRender(const LoadedReference& reference, const Image& linear_rgba);

// One drawing of a camera, timed: wall clock from the draw to the pixels read back, the
// GPU's own time, the readback's share.
struct TimedRender {
  Image linear_rgba;
  double ms = 0.0;
  double gpu_ms = 0.0;
  double readback_ms = 0.0;
};
TimedRender RenderTimed(LumigraphRenderer& renderer, const PinholeCamera& camera, const Rigid3& cam_from_local,
                        const BlendSettings& blend);

// Every reference rendered under `blend`, as sRGB images at the references' sizes.
std::vector<Image> RenderReferences(LumigraphRenderer& renderer, const std::vector<LoadedReference>& references,
                                    const BlendSettings& blend);

// The mean PSNR of sRGB renders (RenderReferences) against their references.
double MeanPsnr(const std::vector<LoadedReference>& references, const std::vector<Image>& renders);

}  // namespace ulr
