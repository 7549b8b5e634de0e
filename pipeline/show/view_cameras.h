// Where to render from: a bundle's own views, its held-out views, an orbit, a camera
// path file (.json, as `ulr view` records), or the cameras of a COLMAP text/binary
// model (PINHOLE or SIMPLE_PINHOLE: undistorted).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/bundle/bundle.h"
#include "io/geometry/similarity3.h"

namespace ulr {

struct NamedCamera {
  std::string name;
  PinholeCamera camera;
  Rigid3 cam_from_local;
};

// `source`: "views", "heldout", "orbit", a camera path (.json), or a COLMAP model directory. Orbit frames use
// `frames`, `width` x `height` and `elevation_deg`. Throws ulr::Error for a model with
// distorted cameras (they must be undistorted first) or an empty selection.
std::vector<NamedCamera> SelectCameras(const Bundle& bundle, const std::string& source, int frames,
                                       int width, int height, double elevation_deg);

// Cameras of a COLMAP model, moved into the bundle's local frame (x_local = x_world - origin).
// With `reference_from_world`, the model is in another frame (a ground truth, say) that
// this similarity maps the bundle's world into; its cameras are carried back first.
std::vector<NamedCamera> CamerasFromColmap(const std::filesystem::path& model_dir, const Bundle& bundle,
                                           const Similarity3* reference_from_world = nullptr);

}  // namespace ulr
