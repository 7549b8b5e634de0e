// What the COLMAP text and binary readers and writers share: the checks that keep a
// model consistent (a track must point at an existing observation) and writable.
// Internal to io/colmap/.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "io/colmap/colmap_model.h"
#include "io/core/error.h"

namespace ulr::colmap_internal {

inline std::string Quoted(std::string_view text) { return StrCat('"', text, '"'); }

// A track must point at an existing observation, or users of the model would index
// out of range. `fail(field, what)` throws.
template <typename FailFn>
void CheckTrack(const ColmapPoint3D& point, const std::map<uint32_t, ColmapImage>& images, FailFn fail) {
  for (size_t i = 0; i < point.track.size(); ++i) {
    const ColmapTrackElement& element = point.track[i];
    const auto image = images.find(element.image_id);
    if (image == images.end()) {
      fail(StrCat("TRACK[", i, "]"),
           StrCat("point3D ", point.point3D_id, " references unknown image id ", element.image_id));
    } else if (element.point2D_idx >= image->second.points2D.size()) {
      fail(StrCat("TRACK[", i, "]"),
           StrCat("point3D ", point.point3D_id, ": POINT2D_IDX ", element.point2D_idx,
                  " out of range, image ", element.image_id, " has ", image->second.points2D.size(),
                  " points2D"));
    }
  }
}

// The three files of a model in one format (".txt" or ".bin"), each read by its reader.
// cameras and images are required; points3D may be absent (a camera-only export is
// still a usable model for rendering): the model then has no points.
template <typename ReadCameras, typename ReadImages, typename ReadPoints>
ColmapModel ReadModelFiles(const std::filesystem::path& dir, std::string_view extension, ReadCameras read_cameras,
                           ReadImages read_images, ReadPoints read_points) {
  ColmapModel model;
  model.cameras = read_cameras(dir / StrCat("cameras", extension));
  model.images = read_images(dir / StrCat("images", extension), model.cameras);
  const std::filesystem::path points_file = dir / StrCat("points3D", extension);
  std::error_code ec;
  if (std::filesystem::exists(points_file, ec)) model.points3D = read_points(points_file, model.images);
  return model;
}

// Refuses, before anything is written, what the format (".txt" or ".bin") could not
// read back; then creates `dir`.
void PrepareModelWrite(const ColmapModel& model, const std::filesystem::path& dir, std::string_view extension);

}  // namespace ulr::colmap_internal
