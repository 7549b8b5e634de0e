// Viewer cameras on an orbit around a bundle's scene: what previews and turntables use.
#pragma once

#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"
#include "io/geometry/scene_frame.h"

namespace ulr {

// Ratio of camera distance to scene radius: the object fills most of the frame.
inline constexpr double kOrbitDistanceInRadii = 3.0;

struct OrbitCamera {
  PinholeCamera camera;
  Rigid3 cam_from_local;
};

// A camera at `azimuth_deg` around the scene's up axis and `elevation_deg` above its
// horizon, looking at the centre, framing the bounding sphere with a 12% margin along
// the short side of a `width` x `height` image.
OrbitCamera MakeOrbitCamera(const SceneFrame& scene, double azimuth_deg, double elevation_deg,
                            int width, int height);

// A camera on a sphere of `distance` around `target`, at `azimuth_deg` around `up` and
// `elevation_deg` above the horizon, looking at the target (azimuth 0 along
// up.unitOrthogonal(), increasing counter-clockwise seen from above).
Rigid3 OrbitPose(const Eigen::Vector3d& target, const Eigen::Vector3d& up, double azimuth_deg,
                 double elevation_deg, double distance);

// Focal length (pixels) that frames a sphere seen from `distance_in_radii` radii away.
double FramingFocal(int width, int height, double distance_in_radii);

}  // namespace ulr
