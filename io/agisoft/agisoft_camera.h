// Agisoft's frame camera model (PhotoScan / Metashape), exactly as the Metashape manual's
// appendix "Camera models" writes it, and the legacy dialect of PhotoScan <= 1.3.
//
//   x = X/Z, y = Y/Z, r^2 = x^2 + y^2             (camera frame: x right, y down, z forward)
//   x' = x(1 + k1 r^2 + k2 r^4 + k3 r^6 + k4 r^8) + (p1 (r^2 + 2x^2) + 2 p2 x y)(1 + p3 r^2 + p4 r^4)
//   y' = y(1 + k1 r^2 + k2 r^4 + k3 r^6 + k4 r^8) + (p2 (r^2 + 2y^2) + 2 p1 x y)(1 + p3 r^2 + p4 r^4)
//   u  = w/2 + cx + x'(f + b1) + y' b2
//   v  = h/2 + cy + y' f
//
// Pixels follow COLMAP's convention (top-left corner (0,0), first pixel centre (0.5,0.5)):
// Agisoft's tie points fit best with no half-pixel shift. Note that p1/p2 sit the other way
// round from OpenCV's: Agisoft p1 multiplies (r^2 + 2x^2), OpenCV's p2 does.
#pragma once

#include <Eigen/Core>

namespace ulr {

struct AgisoftCalibration {
  int width = 0;
  int height = 0;
  double f = 0.0;                    // pixels
  double cx = 0.0, cy = 0.0;         // principal point offset from the image centre, pixels
  double b1 = 0.0, b2 = 0.0;         // affinity and skew, pixels
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0;
  double p1 = 0.0, p2 = 0.0, p3 = 0.0, p4 = 0.0;  // Agisoft's order (see above)
};

// The legacy `<fx>` dialect: absolute principal point, skew, p in OpenCV's order (its
// formula is x' = ... + p2 (r^2 + 2x^2) + 2 p1 x y). Agisoft's mapping: f = fy,
// b1 = fx - fy, b2 = skew; the p terms swap.
struct LegacyAgisoftCalibration {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0, skew = 0.0;
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0;
  double p1 = 0.0, p2 = 0.0;  // OpenCV's order
};
AgisoftCalibration FromLegacy(const LegacyAgisoftCalibration& legacy);

// Ideal (x, y) = (X/Z, Y/Z) -> distorted (x', y').
Eigen::Vector2d AgisoftDistort(const AgisoftCalibration& c, const Eigen::Vector2d& xy);
// A camera-frame point -> pixel (COLMAP's convention). Z <= 0 is the caller's to cull.
Eigen::Vector2d AgisoftImageFromCamera(const AgisoftCalibration& c, const Eigen::Vector3d& x_in_cam);
// Pixel -> ideal (x, y), inverting the distortion by damped Newton iteration (residual
// <= 1e-12 for realistic lenses). Throws ulr::Error where the lens folds over.
Eigen::Vector2d AgisoftCameraFromImage(const AgisoftCalibration& c, const Eigen::Vector2d& pixel);

}  // namespace ulr
