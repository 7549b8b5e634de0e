// The one bundle writer every importer uses (import-colmap, import-psz, reconstruct):
// photos undistorted to pinhole through exact maps (any lens, COLMAP's or Agisoft's),
// masks through the same maps, poses and mesh re-centred in double on the mesh.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "pipeline/import/undistortion.h"

namespace ulr {

// What a bundle is made of when it comes from COLMAP (import-colmap and reconstruct).
struct ColmapBundleInputs {
  const ColmapModel* model = nullptr;  // registered images and their cameras
  std::filesystem::path images;        // the photos, named as in the model
  std::filesystem::path masks;         // optional object masks (any naming FindMask knows)
  TriangleMesh mesh;                   // the proxy, in the model's frame
  int holdout_every = 0;               // every Nth image held out (0: none)
  int max_size = 0;                    // longest side of undistorted images (0: keep)
};

// One photo to undistort into a bundle, whatever it came from (COLMAP, Agisoft).
struct DistortedPhoto {
  std::string name;                  // the view's name (unique, no extension)
  std::filesystem::path photo;       // the photo as taken
  std::filesystem::path mask;        // its object mask, or empty
  // The EXIF orientation another program turned the photo's pixels by (1: none), undone
  // after reading so the pixels are on the grid the camera was calibrated on.
  int turned = 1;
  Lens lens;
  std::string lens_key;              // photos with the same key share one lens (and maps)
  Rigid3 cam_from_world;
};

struct PhotoBundleOptions {
  int holdout_every = 0;  // every Nth photo held out (0: none)
  int max_size = 0;       // longest side of undistorted images (0: keep)
};

// The photos undistorted into a bundle folder (images/, masks/), before the proxy: views
// posed in the photos' own frame (cam_from_local is cam_from_world; FinishBundle
// re-centres them), split into the blend set and the held-out ones.
struct UndistortedPhotos {
  std::vector<BundleView> views;
  std::vector<BundleView> heldout;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // the mean of the cameras' up directions
};
UndistortedPhotos UndistortPhotos(const std::vector<DistortedPhoto>& photos, const PhotoBundleOptions& options,
                                  const std::filesystem::path& directory);

// Re-centres the undistorted views and the mesh (in double) on the mesh and writes
// bundle.json and the mesh into `directory` (where UndistortPhotos wrote the images).
Bundle FinishBundle(const UndistortedPhotos& photos, const TriangleMesh& mesh, const std::filesystem::path& directory,
                    const Provenance& provenance);

// Both: undistorts every photo (and mask) into `directory`, re-centres poses and mesh
// (in double) on the mesh, and writes the bundle there. Throws ulr::Error naming a
// missing or mis-sized photo.
Bundle WriteBundleFromPhotos(const std::vector<DistortedPhoto>& photos, const TriangleMesh& mesh,
                             const PhotoBundleOptions& options, const std::filesystem::path& directory,
                             const Provenance& provenance);

// Undistorts every photo (and mask) into `directory`, re-centres poses and mesh on
// the mesh, and writes the bundle there. Throws ulr::Error naming a missing or
// mis-sized photo or mask.
Bundle WriteBundleFromColmap(const ColmapBundleInputs& inputs, const std::filesystem::path& directory,
                             const Provenance& provenance);

}  // namespace ulr
