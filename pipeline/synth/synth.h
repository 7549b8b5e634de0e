// `ulr synth`: a synthetic captured scene with exact ground truth.
//
// Output directory layout (docs/user-guide.md, "ulr synth"):
//   scene.json            what was made, how, and where every file is
//   photos/               the photos as the camera took them (lens distortion, noise, exposure)
//   photo_masks/          object masks of the photos (--photo-masks: exact, realistic, none)
//   colmap_gt/            ground-truth cameras of the photos, COLMAP text (with distortion)
//   mesh_gt.ply           the ground-truth mesh (object frame)
//   bundle/               the ground-truth lumigraph bundle (undistorted; test views held out)
//   test/                 held-out test views off the capture pattern: images/, masks/, colmap/
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ulr {

struct SynthOptions {
  std::filesystem::path output;      // directory to create (refused if it exists, unless force)
  std::string preset = "ci";         // capture preset: paper, ci, sparse, tiny
  std::string object = "jug";        // jug (glossy bronze, handle, concavities), stone (matte),
                                     // bowl (a thin glossy shell with a wavy rim, on a stand
                                     // that the masks leave out) or collar (an open thin shell of
                                     // polished gold between engraved bands: few points on the polish)
  std::string mode = "orbit";        // orbit: camera moves, lights fixed (a true light field);
                                     // turntable: object turns, lights stay with the camera
  uint64_t seed = 1;                 // everything random (texture, test views, noise) follows it
  int width = 0;                     // photo width; 0 = preset's
  int height = 0;                    // photo height; 0 = preset's aspect applied to width
  int supersampling = 0;             // samples per pixel per axis; 0 = preset's
  int test_views = -1;               // held-out test views; -1 = preset's
  std::string distortion = "none";   // lens: none, simple_radial, radial, opencv, full_opencv
  double distortion_strength = 1.0;  // scales the lens's built-in coefficients
  double noise = 0.002;              // sensor noise sigma, linear units (0 = none)
  double exposure_jitter = 0.0;      // per-photo exposure change, standard deviation in EV
  // Per-photo white balance: each channel's gain exp(N(0, sigma)), drawn for every photo
  // (a camera's auto white balance, a lamp that warms up); 0: none. The true gains
  // (exposure times white balance) go into scene.json beside each photo.
  double white_balance_jitter = 0.0;
  // The lens's fall-off towards the corners, the same in every photo: radiance times
  // 1 + VIGNETTING (r / R)^2 (r from the image's centre, R half its diagonal); 0: none.
  // scene.json's capture says so; the test views are ideal (none).
  double vignetting = 0.0;
  std::string background = "black";  // black, white or cluttered
  std::string image_format = "png";  // png (lossless) or jpg (quality 95)
  // The masks photo_masks/ ships, as a dataset would: exact (the renderer's coverage),
  // realistic (off by a few pixels either way, wobbling, one in ten cut into the object:
  // mask_errors.h) or none (no photo_masks/; the bundle and test views keep exact masks).
  std::string photo_masks = "exact";
  bool force = false;                // replace an existing output of `ulr synth`
  // Tests only: draw unlit white dots of this radius at these object-frame points on a
  // black object instead of its material, to locate known 3-D points in the photos.
  std::vector<Eigen::Vector3d> fiducials;
  double fiducial_radius = 0.02;

  void Check() const;  // throws ulr::Error naming the bad option
};

struct SynthSummary {
  std::filesystem::path output;
  int photos = 0;
  int test_views = 0;
  int width = 0;
  int height = 0;
  std::string gl_description;
  double seconds = 0.0;
};

SynthSummary RunSynth(const SynthOptions& options);
// What the command prints on stdout: where it wrote and what it did.
std::string FormatSynthSummary(const SynthSummary& s);

}  // namespace ulr
