#include "pipeline/eval/scoring.h"

#include <chrono>

#include "io/core/error.h"
#include "io/core/format.h"
#include "pipeline/interrupt.h"

namespace ulr {

std::vector<LoadedReference> LoadReferences(const std::vector<ReferenceView>& views) {
  std::vector<LoadedReference> out;
  out.reserve(views.size());
  for (const ReferenceView& r : views) {
    LoadedReference loaded{r.camera, ReadImage(r.image), r.mask.empty() ? Image() : ReadImage(r.mask)};
    const Image& image = loaded.image;
    if (image.width != r.camera.camera.width || image.height != r.camera.camera.height) {
      ThrowIn(r.image, StrCat("is ", image.width, "x", image.height, " but its camera is ", r.camera.camera.width, "x",
                              r.camera.camera.height));
    }
    const Image& mask = loaded.mask;
    if (!mask.empty() && (mask.width != image.width || mask.height != image.height)) {
      ThrowIn(r.mask, StrCat("is ", mask.width, "x", mask.height, " but its image ", r.image.string(), " is ",
                             image.width, "x", image.height));
    }
    out.push_back(std::move(loaded));
  }
  return out;
}

namespace {

// sRGB at the reference's size: a smaller render is shown upscaled.
Image AsShown(const LoadedReference& reference, const Image& linear_rgba) {
  Image srgb = EncodeSrgb(linear_rgba);
  if (srgb.width != reference.image.width || srgb.height != reference.image.height) {
    srgb = ResizeImage(srgb, reference.image.width, reference.image.height);
  }
  return srgb;
}

}  // namespace

ImageScores ScoreRender(const LoadedReference& reference, const Image& linear_rgba) {
  return ScoreImage(reference.image, AsShown(reference, linear_rgba), reference.mask);
}

MatchedScore ScoreMatchedRender(const LoadedReference& reference, const Image& linear_rgba) {
  return ScoreMatched(reference.image, AsShown(reference, linear_rgba), reference.mask);
}

double PsnrOfRender(const LoadedReference& reference, const Image& linear_rgba) {
  return PsnrInMask(reference.image, AsShown(reference, linear_rgba), reference.mask);
}

TimedRender RenderTimed(LumigraphRenderer& renderer, const PinholeCamera& camera, const Rigid3& cam_from_local,
                        const BlendSettings& blend) {
  using Clock = std::chrono::steady_clock;
  const auto ms_since = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
  TimedRender out;
  const auto start = Clock::now();
  renderer.Draw(camera, cam_from_local, blend);
  out.gpu_ms = renderer.LastDrawGpuMilliseconds();  // waits for the drawing
  const auto drawn = Clock::now();
  out.linear_rgba = renderer.ReadBack();
  out.readback_ms = ms_since(drawn);
  out.ms = ms_since(start);
  return out;
}

std::vector<Image> RenderReferences(LumigraphRenderer& renderer, const std::vector<LoadedReference>& references,
                                    const BlendSettings& blend) {
  std::vector<Image> out;
  out.reserve(references.size());
  for (const LoadedReference& r : references) {
    out.push_back(AsShown(r, renderer.Render(r.camera.camera, r.camera.cam_from_local, blend)));
    ThrowIfInterrupted();
  }
  return out;
}

double MeanPsnr(const std::vector<LoadedReference>& references, const std::vector<Image>& renders) {
  double sum = 0.0;
  for (size_t i = 0; i < references.size(); ++i) sum += PsnrInMask(references[i].image, renders[i], references[i].mask);
  return sum / static_cast<double>(references.size());
}

}  // namespace ulr
