// Object masks estimated from the photos when none are given: each photo segmented by
// GrabCut (OpenCV: colour models of object and background, then a graph cut), seeded by
// the reconstruction itself. The sparse points where the cameras look are the object:
// the pixels where a photo sees one are object for sure; the pixels where it sees a
// point of the room are background for sure, and so is everything well outside the
// outline of the object's points projected (front and back: all of them lie inside
// its silhouette). GrabCut decides the band between.
//
// The estimates are masks "as drawn" (off by pixels, now and then cut or swollen): the
// proxy takes them as evidence (the voted visual hull), the bundle as its views' masks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/colmap/colmap_model.h"
#include "pipeline/proxy/proxy_points.h"

namespace ulr {

struct MaskEstimateOptions {
  // Longest side GrabCut segments at: its cost grows with the pixels, and a mask's
  // outline needs no more; the mask is scaled back to the photo's size.
  int working_size = 640;
  // GrabCut's rounds of fitting the colour models and cutting again; 0: the outline of
  // the object's projected points is the mask.
  int iterations = 5;
  // Beyond the outline of the object's projected points widened by this share of its
  // size, a pixel is background for sure (the points miss thin parts and extremities).
  double hull_margin = 0.15;
  // Photos segmented at once.
  int threads = 1;

  // What decides the masks (these options and the method's own constants), for the
  // workspace stage's key: a change reruns the estimate. Not the threads.
  std::string Key() const;
};

struct EstimatedMasks {
  std::filesystem::path folder;   // NAME.png (COLMAP's layout) per registered photo
  size_t photos = 0;
  size_t seeded_only = 0;         // photos with too few points in view: the points' outline kept as is
  double median_object_share = 0.0;  // of the photo
  double median_hull_share = 0.0;    // of the outline of the object's projected points
  std::string Describe() const;
};

// Writes into `folder` (created) one mask per registered image of `model`, from its
// photo in `photos`. `object_ids`: the sparse points of the object; `room_ids`: reliable
// points that are not. Throws ulr::Error naming the photo that cannot be read or is
// not its camera's size.
EstimatedMasks EstimateObjectMasks(const ColmapModel& model, const std::filesystem::path& photos,
                                   const std::vector<uint64_t>& object_ids, const std::vector<uint64_t>& room_ids,
                                   const std::filesystem::path& folder, const MaskEstimateOptions& options = {});

// The same, seeded as reconstruct and import-psz seed it: the model's reliable points
// (ReliablePoints at `max_error_px`) inside the ball the cameras look at are the object,
// the other reliable ones the room; `folder` replaced. None when the cameras do not
// converge on one place (a facade): then nothing says where an object is
// (kNoObjectToMask says so).
std::optional<EstimatedMasks> EstimateObjectMasksWhereCamerasLook(const ColmapModel& model,
                                                                  const std::filesystem::path& photos,
                                                                  double max_error_px,
                                                                  const std::filesystem::path& folder,
                                                                  const MaskEstimateOptions& options = {});
inline constexpr const char* kNoObjectToMask =
    "none (the cameras do not converge on one place: no object to estimate masks of)";

}  // namespace ulr
