// The views `ulr eval` and `ulr bench` score renders against: the bundle's held-out
// views, or a directory of reference photos with their COLMAP cameras.
#pragma once

#include <filesystem>
#include <vector>

#include "io/bundle/bundle.h"
#include "pipeline/show/view_cameras.h"

namespace ulr {

struct ReferenceView {
  NamedCamera camera;
  std::filesystem::path image;
  std::filesystem::path mask;  // empty: none
};

// `reference` empty: the bundle's held-out views (an error when it has none). Else a
// directory with colmap/ (PINHOLE cameras), images/ and optional masks/, as `ulr synth`
// writes OUT/test; `reference_from_world` (optional) carries its cameras into the bundle.
std::vector<ReferenceView> ReferenceViews(const std::filesystem::path& bundle_dir,
                                          const std::filesystem::path& reference, const Bundle& bundle,
                                          const Similarity3* reference_from_world);

}  // namespace ulr
