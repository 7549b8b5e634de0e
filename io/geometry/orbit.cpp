#include "io/geometry/orbit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "io/geometry/angles.h"

namespace ulr {

double FramingFocal(int width, int height, double distance_in_radii) {
  const double half_angle = std::asin(1.0 / distance_in_radii) * 1.12;
  return 0.5 * std::min(width, height) / std::tan(half_angle);
}

Rigid3 OrbitPose(const Eigen::Vector3d& target, const Eigen::Vector3d& up_direction,
                 double azimuth_deg, double elevation_deg, double distance) {
  // A right-handed horizon basis (east, north, up) around the up axis.
  const Eigen::Vector3d up = up_direction.normalized();
  const Eigen::Vector3d east = up.unitOrthogonal();
  const Eigen::Vector3d north = up.cross(east);
  const double az = Radians(azimuth_deg);
  const double el = Radians(elevation_deg);
  const Eigen::Vector3d direction =
      std::cos(el) * (std::cos(az) * east + std::sin(az) * north) + std::sin(el) * up;
  return LookAt(target + distance * direction, target, up);
}

OrbitCamera MakeOrbitCamera(const SceneFrame& scene, double azimuth_deg, double elevation_deg,
                            int width, int height) {
  const double f = FramingFocal(width, height, kOrbitDistanceInRadii);
  return {{width, height, f, f, 0.5 * width, 0.5 * height},
          OrbitPose(scene.center, scene.up, azimuth_deg, elevation_deg,
                    kOrbitDistanceInRadii * scene.radius)};
}

}  // namespace ulr
