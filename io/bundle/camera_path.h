// Camera paths: the file `ulr view` records and `ulr render` / `ulr view` replay.
//
// JSON, in a bundle's local frame, the bundle's camera conventions (docs/bundle-format.md):
//   {"format": "ulr-camera-path", "version": 1,
//    "frames": [{"name": "frame_000", "width": 640, "height": 480, "fx": ..., "fy": ...,
//                "cx": ..., "cy": ..., "R": [[...], [...], [...]], "t": [...]}, ...]}
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"

namespace ulr {

struct CameraPathFrame {
  std::string name;
  PinholeCamera camera;
  Rigid3 cam_from_local;
};

// Throws ulr::Error naming the file and field (bad pose, focal <= 0, unknown version...).
std::vector<CameraPathFrame> ReadCameraPath(const std::filesystem::path& file);

// Validates, then writes to a temporary file and renames: never half-written.
void WriteCameraPath(const std::filesystem::path& file, const std::vector<CameraPathFrame>& frames);

}  // namespace ulr
