// Masks as datasets ship them, not as the renderer knows them: drawn by hand or
// thresholded, they sit a few pixels off the true outline either way, wobble along it,
// and now and then cut a piece out of the object. `ulr synth --photo-masks realistic`
// gives the photos such masks (the bundle and the test views keep the exact ones: they
// are the ground truth), so the proxy can be tested against what real captures bring.
#pragma once

#include <cstdint>
#include <string>

#include "io/image/image.h"

namespace ulr {

// What was done to one photo's mask, in that photo's pixels; recorded in scene.json.
struct MaskError {
  double offset_px = 0.0;    // outline moved outwards (> 0: dilated) or inwards (< 0: eroded)
  double jitter_px = 0.0;    // peak of the smooth wobble along the outline
  double cut_radius_px = 0.0;  // > 0: a disc of this radius cut out of the object
  double cut_x = 0.0, cut_y = 0.0;  // the disc's centre (pixels)
  uint64_t pattern = 0;        // seeds the wobble and the cut's place

  bool Cuts() const { return cut_radius_px > 0; }
};

// The error for photo `index` of a capture `width` pixels wide: an offset of up to
// 0.6% of the width (at least 2 px) either way, a wobble of 0.3% (at least 1 px), and
// for one photo in ten a cut of a fifth of the object's size into its lower half. The
// cut's centre is placed by ApplyMaskError, which sees the object.
MaskError DrawMaskError(uint64_t seed, size_t index, int width);

// `mask` (0/1) with `error` applied; the cut's centre, when there is one, is written
// back into `error`. Deterministic in `error.pattern`.
Image ApplyMaskError(const Image& mask, MaskError& error);

}  // namespace ulr
