// What a COLMAP 3.8 database (database.db, SQLite) says about its photos: their names,
// how many features each has, and which pairs geometric verification kept with how
// many inlier matches (the view graph); and clearing the matches. Layout: COLMAP's
// src/base/database.cc (tables images, keypoints, two_view_geometries).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ulr {

struct VerifiedPair {
  std::string image1;  // image names as in the database (paths below the photo folder)
  std::string image2;
  int inliers = 0;     // matches consistent with the pair's two-view geometry
};

struct ColmapViewGraph {
  std::map<std::string, int> features;  // image name -> keypoint count
  std::vector<VerifiedPair> pairs;      // only pairs with at least one inlier
};

// COLMAP packs an image pair into one integer: id1 * 2147483647 + id2 with id1 < id2.
struct ImagePairIds {
  uint32_t image_id1 = 0;
  uint32_t image_id2 = 0;
};
ImagePairIds ImagePairFromId(uint64_t pair_id);

// The ids COLMAP gave each image (by name) and its camera: a model written for
// point_triangulator must use the database's ids.
struct ColmapDatabaseImage {
  uint32_t image_id = 0;
  uint32_t camera_id = 0;
};
std::map<std::string, ColmapDatabaseImage> ReadColmapDatabaseImages(const std::filesystem::path& database);

// Throws ulr::Error naming the file when it is not a COLMAP database.
ColmapViewGraph ReadColmapViewGraph(const std::filesystem::path& database);

// Deletes every match and two-view geometry, keeping the images and their features:
// COLMAP's matchers skip a pair that already has matches, so matching again with other
// options (or pairs) must start from none. Throws ulr::Error naming the file.
void ClearColmapMatches(const std::filesystem::path& database);

// COLMAP's SIFT keeps whole scale levels, coarsest first, until their keypoints pass its
// max_num_features, and then every orientation of them: 1.5x the cap and more. This
// keeps at most `cap` (by image name) of each image's features, the coarsest (the last
// rows, as COLMAP stores them), keypoints and descriptors alike. Images not named keep
// theirs. Before matching only (matches index the features). Returns how many images
// were cut.
size_t KeepCoarsestFeatures(const std::filesystem::path& database, const std::map<std::string, int>& cap);

}  // namespace ulr
