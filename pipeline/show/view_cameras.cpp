#include "pipeline/show/view_cameras.h"

#include <cstdio>

#include "io/bundle/camera_path.h"
#include "io/colmap/colmap_model.h"
#include "io/core/error.h"
#include "io/geometry/camera_model.h"
#include "io/geometry/orbit.h"

namespace ulr {
namespace {

std::vector<NamedCamera> FromViews(const std::vector<BundleView>& views) {
  std::vector<NamedCamera> cameras;
  for (const BundleView& v : views) cameras.push_back({v.name, v.camera, v.cam_from_local});
  return cameras;
}

}  // namespace

std::vector<NamedCamera> CamerasFromColmap(const std::filesystem::path& model_dir, const Bundle& bundle,
                                           const Similarity3* reference_from_world) {
  const ColmapModel model = ReadColmapModel(model_dir);
  std::vector<NamedCamera> cameras;
  for (const auto& [id, image] : model.images) {
    const CameraIntrinsics& intrinsics = model.cameras.at(image.camera_id).intrinsics;
    if (!IsPinhole(intrinsics)) {
      throw Error(StrCat(model_dir.string(), ": image ", image.name, " uses a ",
                         CameraModelName(intrinsics.model),
                         " camera; render cameras must be undistorted (PINHOLE or SIMPLE_PINHOLE)"));
    }
    const Rigid3 cam_from_world = reference_from_world ? reference_from_world->CamFromModel(image.CamFromWorld())
                                                       : image.CamFromWorld();
    const Rigid3 cam_from_local = CamFromLocal(cam_from_world, bundle.origin);
    const std::string stem = std::filesystem::path(image.name).stem().string();
    cameras.push_back({stem, PinholeOf(intrinsics), cam_from_local});
  }
  return cameras;
}

std::vector<NamedCamera> SelectCameras(const Bundle& bundle, const std::string& source, int frames,
                                       int width, int height, double elevation_deg) {
  std::vector<NamedCamera> cameras;
  if (source == "views") {
    cameras = FromViews(bundle.views);
  } else if (source == "heldout") {
    cameras = FromViews(bundle.heldout_views);
    if (cameras.empty()) throw Error("--cameras heldout: the bundle has no held-out views");
  } else if (source == "orbit") {
    for (int i = 0; i < frames; ++i) {
      const OrbitCamera orbit = MakeOrbitCamera(bundle.scene, 360.0 * i / frames, elevation_deg, width, height);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03d", i);
      cameras.push_back({name, orbit.camera, orbit.cam_from_local});
    }
  } else if (std::filesystem::path(source).extension() == ".json") {
    for (const CameraPathFrame& f : ReadCameraPath(source)) {
      cameras.push_back({f.name, f.camera, f.cam_from_local});
    }
  } else {
    cameras = CamerasFromColmap(source, bundle);
  }
  if (cameras.empty()) throw Error(StrCat("--cameras ", source, ": no cameras to render"));
  return cameras;
}

}  // namespace ulr
