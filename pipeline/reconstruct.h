// `ulr reconstruct PHOTOS OUT`: photos -> lumigraph bundle through COLMAP's CLI.
//
// Stages (each skipped when its stamp in the workspace says it already ran with the
// same inputs and options; each COLMAP call's log kept there):
//   features  feature_extractor, SIMPLE_RADIAL, one camera, CPU SIFT (no CUDA needed)
//   matching  exhaustive_matcher with guided matching (sets of up to 250 photos)
//   mapping   mapper; when it registers under 95% of the photos, again with relaxed
//             initial-pair settings, keeping the better model (the largest)
//   proxy     sparse points (track >= 3, error < 2 px) with normals towards the cameras
//             that see them -> poisson_mesher (depth 8, trim 5; lower trims if empty)
//   bundle    undistortion with exact maps, re-centring, packing (as import-colmap)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ulr {

struct ReconstructOptions {
  std::filesystem::path photos;     // folder of photos
  std::filesystem::path output;     // bundle directory to create
  std::filesystem::path workspace;  // COLMAP's files and logs; default: OUTPUT.workspace beside it
  std::filesystem::path masks;      // optional object masks, NAME.png (COLMAP's mask_path)
  std::filesystem::path mesh;       // optional: your own proxy mesh in the reconstruction's frame
  std::string camera_model = "SIMPLE_RADIAL";  // COLMAP camera model shared by all photos
  int holdout_every = 0;            // every Nth photo held out for `ulr eval` (0: none)
  int threads = 0;                  // COLMAP threads; 0: all cores
  bool force = false;               // replace an existing bundle
  void Check() const;
};

struct StageTime {
  std::string stage;
  double seconds;
  bool reused;  // skipped: done before with the same inputs
};

struct ReconstructSummary {
  std::filesystem::path output;
  int photos = 0;
  int registered = 0;
  std::vector<std::string> unregistered;  // photo names COLMAP left out
  std::string proxy_route;                // "sparse points + poisson_mesher (trim 5)" or "--mesh"
  std::string colmap_version;
  std::vector<StageTime> stages;
};

ReconstructSummary RunReconstruct(const ReconstructOptions& options);

}  // namespace ulr
