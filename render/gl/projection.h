// OpenGL clip space from the bundle's pinhole cameras.
//
// Framebuffer row r holds image row r (top row first), so glReadPixels returns the
// image in the file's order without a flip. This mirrors y, which flips triangle
// winding: renderers that cull faces set glFrontFace(GL_CW) for outward CCW meshes.
#pragma once

#include <Eigen/Core>

#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"

namespace ulr {

// clip_from_cam for a camera with x right, y down, z forward. A pixel position (u, v)
// in COLMAP's convention (pixel centres at +0.5) maps to framebuffer pixel (u, v):
// x_ndc = 2u/W - 1, y_ndc = 2v/H - 1. Depth maps z in [near, far] to [-1, 1].
Eigen::Matrix4d ClipFromCamera(const PinholeCamera& camera, double near, double far);

// Clip space of a camera (cam_from_frame: the frame the scene is in) with its near and
// far planes round a sphere of `radius` at the frame's origin, `margin` radii either
// side of its centre's depth (the near plane never at or behind the camera).
Eigen::Matrix4d ClipAroundSphere(const PinholeCamera& camera, const Rigid3& cam_from_frame, double radius,
                                 double margin);

// A 4x4 in float for glUniformMatrix4fv (column-major, as Eigen stores it).
Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m);

}  // namespace ulr
