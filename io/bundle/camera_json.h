// A posed pinhole camera in ulr's JSON files (bundle views, camera paths): the fields
// width, height, fx, fy, cx, cy, R (3x3, rows) and t, with cam_from_local = [R | t].
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/core/json_reader.h"
#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"

namespace ulr {

// A 3-vector and a 3x3 matrix (as rows), as every ulr JSON file writes them.
inline nlohmann::ordered_json VectorJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline nlohmann::ordered_json MatrixRowsJson(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

// "R" and "t" of a pose.
inline nlohmann::ordered_json PoseJson(const Rigid3& pose) {
  return {{"R", MatrixRowsJson(pose.rotation)}, {"t", VectorJson(pose.translation)}};
}

// Adds the camera's fields to `object` (after whatever it holds: the order is kept).
inline void AppendCameraJson(const PinholeCamera& camera, const Rigid3& cam_from_local, nlohmann::ordered_json& object) {
  object["width"] = camera.width;
  object["height"] = camera.height;
  object["fx"] = camera.fx;
  object["fy"] = camera.fy;
  object["cx"] = camera.cx;
  object["cy"] = camera.cy;
  object.update(PoseJson(cam_from_local));
}

// Reads them back; values are checked by type and finiteness here, by meaning
// (positive focal, orthonormal R) by the caller.
inline PinholeCamera ReadCameraJson(const JsonReader& in, const nlohmann::json& object, const std::string& field) {
  return {in.Integer(object, "width", field), in.Integer(object, "height", field), in.Number(object, "fx", field),
          in.Number(object, "fy", field),     in.Number(object, "cx", field),      in.Number(object, "cy", field)};
}
inline Rigid3 ReadPoseJson(const JsonReader& in, const nlohmann::json& object, const std::string& field) {
  return {in.Matrix3(object, "R", field), in.Vector3(object, "t", field)};
}

}  // namespace ulr
