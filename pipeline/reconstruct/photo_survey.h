// The photos of a folder, checked before COLMAP sees them: which decode, which are
// byte-identical copies, and which share one camera (the same body, focal length and
// size: COLMAP then estimates one set of intrinsics for them).
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ulr {

struct CameraGroup {
  std::string label;            // e.g. "NIKON D810, 50 mm, 7360x4912" or "320x240, no EXIF"
  int width = 0;
  int height = 0;
  double focal_length_px = 0.0;  // EXIF's, as a starting value for COLMAP; 0: unknown
  std::vector<std::string> photos;
};

struct PhotoSurvey {
  std::vector<std::string> photos;       // usable photos, sorted by name, no copies
  std::vector<CameraGroup> groups;       // every usable photo in exactly one group
  std::vector<std::string> unreadable;   // "NAME: why" (only when skipping them)
  std::vector<std::pair<std::string, std::string>> duplicates;  // (left out, copy of)
  std::vector<std::string> rotated;      // EXIF orientation other than "as stored"
  // The photos in the order they were taken: by EXIF capture time where every photo has
  // one (ties and the rest by name), else by name read as a person does (IMG_9 before
  // IMG_10).
  std::vector<std::string> capture_order;
  std::string capture_order_source;      // "EXIF capture time" or "file names"
  int other_files = 0;                   // files without a photo extension, ignored
};

// Throws ulr::Error naming the folder when it holds no photo, and naming every photo that
// does not decode unless `skip_unreadable` (then they are listed in `unreadable`).
// Files named in `not_photos` (e.g. masks kept beside the photos) are left out.
PhotoSurvey SurveyPhotos(const std::filesystem::path& folder, bool skip_unreadable,
                         const std::set<std::string>& not_photos = {});

// The files of `folder` with a photo extension (.jpg, .png, .tif, ...; any case), sorted.
std::vector<std::filesystem::path> PhotoFilesIn(const std::filesystem::path& folder);

// One line per finding worth a warning (copies, unreadable photos skipped, rotations,
// several cameras), for stderr.
std::vector<std::string> SurveyWarnings(const PhotoSurvey& survey);

}  // namespace ulr
