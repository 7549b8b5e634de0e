// `ulr import-colmap`: a lumigraph bundle from a COLMAP sparse model, its photos and a
// proxy mesh: photos undistorted to pinhole (exact maps), poses and mesh re-centred.
#pragma once

#include <filesystem>

#include "io/bundle.h"
#include "io/colmap_model.h"
#include "pipeline/undistortion.h"

namespace ulr {

// What a bundle is made of when it comes from COLMAP (import-colmap and reconstruct).
struct ColmapBundleInputs {
  const ColmapModel* model = nullptr;  // registered images and their cameras
  std::filesystem::path images;        // the photos, named as in the model
  std::filesystem::path masks;         // optional object masks (NAME.png)
  TriangleMesh mesh;                   // the proxy, in the model's frame
  int holdout_every = 0;               // every Nth image held out (0: none)
  int max_size = 0;                    // longest side of undistorted images (0: keep)
};

// The mask of a photo: MASKS/NAME.png (COLMAP's mask_path layout, e.g. IMG_1.JPG.png) or
// MASKS/STEM.png; empty when neither exists.
std::filesystem::path FindMask(const std::filesystem::path& masks, const std::string& image_name);
// FindMask, or ulr::Error naming the mask folder and the file expected there.
std::filesystem::path RequireMask(const std::filesystem::path& masks, const std::string& image_name);

// One photo to undistort into a bundle, whatever it came from (COLMAP, Agisoft).
struct DistortedPhoto {
  std::string name;                  // the view's name (unique, no extension)
  std::filesystem::path photo;       // the photo as taken
  std::filesystem::path mask;        // its object mask, or empty
  Lens lens;
  std::string lens_key;              // photos with the same key share one lens (and maps)
  Rigid3 cam_from_world;
};

struct PhotoBundleOptions {
  int holdout_every = 0;  // every Nth photo held out (0: none)
  int max_size = 0;       // longest side of undistorted images (0: keep)
};

// Undistorts every photo (and mask) into `directory`, re-centres poses and mesh (in
// double) on the mesh, and writes the bundle there. Throws ulr::Error naming a missing or
// mis-sized photo.
Bundle WriteBundleFromPhotos(const std::vector<DistortedPhoto>& photos, const TriangleMesh& mesh,
                             const PhotoBundleOptions& options, const std::filesystem::path& directory,
                             const Provenance& provenance);

// Undistorts every photo (and mask) into `directory`, re-centres poses and mesh on
// the mesh, and writes the bundle there. Throws ulr::Error naming a missing or
// mis-sized photo or mask.
Bundle WriteBundleFromColmap(const ColmapBundleInputs& inputs, const std::filesystem::path& directory,
                             const Provenance& provenance);

struct ImportColmapOptions {
  std::filesystem::path sparse;   // COLMAP model directory (cameras/images .bin or .txt)
  std::filesystem::path images;   // the photos, named as in the model
  std::filesystem::path mesh;     // the proxy mesh (PLY), in the model's frame
  std::filesystem::path masks;    // optional: object masks, NAME.png or NAME (COLMAP's mask_path)
  std::filesystem::path output;   // bundle directory to create
  int holdout_every = 0;          // every Nth photo is held out for `ulr eval` (0: none)
  int max_size = 0;               // longest side of undistorted images (0: the photos')
  bool force = false;             // replace an existing bundle
  void Check() const;
};

struct ImportSummary {
  std::filesystem::path output;
  int views = 0;
  int heldout = 0;
  double seconds = 0.0;
};

ImportSummary RunImportColmap(const ImportColmapOptions& options);

}  // namespace ulr
