// How a synthetic photo is formed from rendered radiance: the lens (distortion, by
// resampling a wider pinhole render), the anti-aliasing filter (supersampling), and
// the sensor (exposure, noise, clipping, sRGB encoding).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/camera_model.h"
#include "io/geometry/pinhole_camera.h"
#include "io/image/image.h"

namespace ulr {

// For one photo camera: the pinhole camera to render, and where each of the photo's
// supersamples falls in that render. The same for every photo sharing the camera.
struct LensResampler {
  int photo_width = 0;
  int photo_height = 0;
  int supersampling = 1;      // samples per pixel along each axis
  PinholeCamera render_camera;  // covers every supersample, at `supersampling` x resolution
  // Render-camera pixel position (COLMAP convention) of each supersample, photo row-major,
  // then supersample row-major inside the pixel.
  std::vector<Eigen::Vector2f> sample_positions;
};

// Builds the resampler: each supersample's position in the photo is undistorted to a
// ray and projected into the render camera. Throws ulr::Error when the render camera
// would exceed `max_render_size` pixels on a side.
LensResampler MakeLensResampler(const CameraIntrinsics& photo_camera, int supersampling,
                                int max_render_size);

// Photo-sized image: the mean of the bilinear samples of `render` at each pixel's
// supersample positions (a box filter over the pixel). Keeps all channels.
Image ResampleToPhoto(const Image& render, const LensResampler& resampler);

struct SensorResponse {
  double exposure = 1.0;     // linear gain applied to radiance
  Eigen::Vector3d white_balance = Eigen::Vector3d::Ones();  // and per channel (R, G, B)
  double noise_sigma = 0.0;  // Gaussian noise, linear units (1 = white), after exposure
  uint64_t noise_seed = 0;
  // The lens's fall-off: radiance times 1 + vignetting (r / R)^2, r the distance from the
  // image's centre and R half its diagonal (-0.3: corners at 70%); 0: none.
  double vignetting = 0.0;
};

// The vignetting factor at pixel (x, y) (its centre at +0.5) of a width x height photo.
double VignettingFactor(double vignetting, int x, int y, int width, int height);

// Linear RGBA radiance -> sRGB-encoded RGB in [0, 1], as an 8-bit camera records it:
// gain and vignetting, additive Gaussian noise, clip to [0, 1], encode. Deterministic in noise_seed.
Image DevelopPhoto(const Image& radiance_rgba, const SensorResponse& sensor);

// Binary object mask from the render's coverage (alpha) channel: 1 where at least
// half the pixel is covered by the object.
Image CoverageMask(const Image& rgba);

}  // namespace ulr
