#include "pipeline/synth/photo_formation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "io/core/error.h"

namespace ulr {
namespace {

Eigen::Vector2d SupersampleInPhoto(int x, int y, int i, int j, int supersampling) {
  return {x + (i + 0.5) / supersampling, y + (j + 0.5) / supersampling};
}

// Bilinear sample at a pixel position in COLMAP's convention (centres at +0.5),
// clamped at the border.
void SampleBilinear(const Image& image, double px, double py, float* out) {
  const double fx = std::clamp(px - 0.5, 0.0, image.width - 1.0);
  const double fy = std::clamp(py - 0.5, 0.0, image.height - 1.0);
  const int x0 = std::min(static_cast<int>(fx), image.width - 2 < 0 ? 0 : image.width - 2);
  const int y0 = std::min(static_cast<int>(fy), image.height - 2 < 0 ? 0 : image.height - 2);
  const int x1 = std::min(x0 + 1, image.width - 1);
  const int y1 = std::min(y0 + 1, image.height - 1);
  const float ax = static_cast<float>(fx - x0), ay = static_cast<float>(fy - y0);
  for (int c = 0; c < image.channels; ++c) {
    const float top = (1 - ax) * image.at(x0, y0, c) + ax * image.at(x1, y0, c);
    const float bottom = (1 - ax) * image.at(x0, y1, c) + ax * image.at(x1, y1, c);
    out[c] = (1 - ay) * top + ay * bottom;
  }
}

}  // namespace

LensResampler MakeLensResampler(const CameraIntrinsics& photo_camera, int supersampling,
                                int max_render_size) {
  if (supersampling < 1) throw Error("supersampling must be >= 1");
  LensResampler r;
  r.photo_width = photo_camera.width;
  r.photo_height = photo_camera.height;
  r.supersampling = supersampling;
  const int s = supersampling;
  const double fx = FocalX(photo_camera), fy = FocalY(photo_camera);
  const double cx = PrincipalX(photo_camera), cy = PrincipalY(photo_camera);

  // Undistort every supersample once; the same rays serve every photo.
  std::vector<Eigen::Vector2d> rays;
  rays.reserve(static_cast<size_t>(r.photo_width) * r.photo_height * s * s);
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int y = 0; y < r.photo_height; ++y) {
    for (int x = 0; x < r.photo_width; ++x) {
      for (int j = 0; j < s; ++j) {
        for (int i = 0; i < s; ++i) {
          const Eigen::Vector2d xy =
              CameraFromImage(photo_camera, SupersampleInPhoto(x, y, i, j, s));
          rays.push_back(xy);
          lo = lo.cwiseMin(xy);
          hi = hi.cwiseMax(xy);
        }
      }
    }
  }
  // Render at s x the photo's focal length, just wide enough for every ray (plus a
  // pixel of margin for the bilinear footprint). Without distortion this reproduces the
  // photo's own frame at s x resolution, and samples fall on render pixel centres.
  PinholeCamera& rc = r.render_camera;
  rc.fx = s * fx;
  rc.fy = s * fy;
  const double left = std::min(lo.x() * rc.fx, -s * cx) - 1.0;
  const double top = std::min(lo.y() * rc.fy, -s * cy) - 1.0;
  const double right = std::max(hi.x() * rc.fx, s * (r.photo_width - cx)) + 1.0;
  const double bottom = std::max(hi.y() * rc.fy, s * (r.photo_height - cy)) + 1.0;
  if (IsPinhole(photo_camera)) {
    rc.cx = s * cx;
    rc.cy = s * cy;
    rc.width = s * r.photo_width;
    rc.height = s * r.photo_height;
  } else {
    rc.cx = std::ceil(-left);
    rc.cy = std::ceil(-top);
    rc.width = static_cast<int>(std::ceil(rc.cx + right));
    rc.height = static_cast<int>(std::ceil(rc.cy + bottom));
  }
  if (rc.width > max_render_size || rc.height > max_render_size) {
    throw Error(StrCat("the lens needs a ", rc.width, "x", rc.height,
                       " render, over this GL driver's limit of ", max_render_size,
                       "; lower --supersampling or the distortion"));
  }
  r.sample_positions.reserve(rays.size());
  for (const Eigen::Vector2d& xy : rays) {
    r.sample_positions.emplace_back(static_cast<float>(xy.x() * rc.fx + rc.cx),
                                    static_cast<float>(xy.y() * rc.fy + rc.cy));
  }
  return r;
}

Image ResampleToPhoto(const Image& render, const LensResampler& r) {
  if (render.width != r.render_camera.width || render.height != r.render_camera.height) {
    throw Error("ResampleToPhoto: render size does not match the resampler");
  }
  Image photo(r.photo_width, r.photo_height, render.channels);
  const int n = r.supersampling * r.supersampling;
  std::vector<float> sample(static_cast<size_t>(render.channels));
  size_t k = 0;
  for (int y = 0; y < r.photo_height; ++y) {
    for (int x = 0; x < r.photo_width; ++x) {
      for (int i = 0; i < n; ++i, ++k) {
        SampleBilinear(render, r.sample_positions[k].x(), r.sample_positions[k].y(), sample.data());
        for (int c = 0; c < render.channels; ++c) photo.at(x, y, c) += sample[c];
      }
      for (int c = 0; c < render.channels; ++c) photo.at(x, y, c) /= static_cast<float>(n);
    }
  }
  return photo;
}

double VignettingFactor(double vignetting, int x, int y, int width, int height) {
  const double dx = x + 0.5 - 0.5 * width, dy = y + 0.5 - 0.5 * height;
  const double half_diagonal_squared = 0.25 * (static_cast<double>(width) * width + static_cast<double>(height) * height);
  return 1.0 + vignetting * (dx * dx + dy * dy) / half_diagonal_squared;
}

Image DevelopPhoto(const Image& radiance, const SensorResponse& sensor) {
  Image photo(radiance.width, radiance.height, 3);
  std::mt19937_64 rng(sensor.noise_seed);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const bool noisy = sensor.noise_sigma > 0.0;
  for (int y = 0; y < radiance.height; ++y) {
    for (int x = 0; x < radiance.width; ++x) {
      const double fall_off =
          sensor.vignetting == 0.0 ? 1.0 : VignettingFactor(sensor.vignetting, x, y, radiance.width, radiance.height);
      for (int c = 0; c < 3; ++c) {
        double v = fall_off * sensor.exposure * sensor.white_balance[c] * radiance.at(x, y, c);
        if (noisy) v += sensor.noise_sigma * gaussian(rng);
        photo.at(x, y, c) = LinearToSrgb(static_cast<float>(std::clamp(v, 0.0, 1.0)));
      }
    }
  }
  return photo;
}

Image CoverageMask(const Image& rgba) {
  Image mask(rgba.width, rgba.height, 1);
  for (int y = 0; y < rgba.height; ++y) {
    for (int x = 0; x < rgba.width; ++x) {
      mask.at(x, y, 0) = rgba.at(x, y, 3) >= 0.5f ? 1.0f : 0.0f;
    }
  }
  return mask;
}

}  // namespace ulr
