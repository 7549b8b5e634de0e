// `ulr import-colmap`: a lumigraph bundle from a COLMAP sparse model, its photos and a
// proxy mesh: photos undistorted to pinhole (exact maps), poses and mesh re-centred.
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/appearance/appearance.h"

namespace ulr {

struct ImportColmapOptions {
  std::filesystem::path sparse;   // COLMAP model directory (cameras/images .bin or .txt)
  std::filesystem::path images;   // the photos, named as in the model
  std::filesystem::path mesh;     // the proxy mesh (PLY), in the model's frame
  std::filesystem::path masks;    // optional: object masks, any naming FindMask knows (io/image/mask.h)
  std::filesystem::path output;   // bundle directory to create
  int holdout_every = 0;          // every Nth photo is held out for `ulr eval` (0: none)
  int max_size = 0;               // longest side of undistorted images (0: the photos')
  bool force = false;             // replace an existing bundle
  AppearanceOptions appearance;   // the photos' gains, fitted once the bundle is made
  void Check() const;
};

struct ImportSummary {
  std::filesystem::path output;
  int views = 0;
  int heldout = 0;
  double seconds = 0.0;
  std::string appearance;  // what the appearance stage chose and why
};

ImportSummary RunImportColmap(const ImportColmapOptions& options);
// What the command prints on stdout: where it wrote and what it did.
std::string FormatImportSummary(const ImportSummary& s);

}  // namespace ulr
