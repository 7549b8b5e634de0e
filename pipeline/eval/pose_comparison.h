// Camera poses of a reconstruction against a reference (ground truth, or a measured
// calibration such as Middlebury's): the similarity that best maps the model's camera
// centres onto the reference's (Umeyama, least squares), then per-camera rotation and
// centre errors in the reference frame.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/rigid3.h"
#include "io/geometry/similarity3.h"

namespace ulr {

struct PoseError {
  std::string name;
  double rotation_deg = 0.0;   // angle of R_reference * R_aligned^T
  double center_error = 0.0;   // |c_reference - S(c_model)|, reference units
  // Its part along the reference camera's optical axis: a camera's distance to what it
  // sees is its least constrained coordinate (features spread over a small angle).
  double center_error_along_axis = 0.0;
};

struct PoseComparison {
  Similarity3 reference_from_model;
  std::vector<PoseError> views;           // cameras present in both, by name
  std::vector<std::string> only_in_reference;  // e.g. photos the reconstruction left out
  double common_rotation_deg = 0.0;  // the rotation shared by all errors (see .cpp)
  double median_rotation_beyond_common_deg = 0.0;  // errors once that shared part is removed
  std::string worst_rotation_view;
  std::string worst_center_view;
  double worst_center_error_along_axis = 0.0;
  double median_rotation_deg = 0.0;
  double worst_rotation_deg = 0.0;
  double median_center_error = 0.0;
  double worst_center_error = 0.0;
};

// Both maps: image name -> cam_from_world in their own frames. Needs 3 cameras in common
// whose centres are not collinear; throws ulr::Error otherwise.
PoseComparison ComparePoses(const std::map<std::string, Rigid3>& model,
                            const std::map<std::string, Rigid3>& reference);

// Poses read from a bundle directory (its views and held-out views, in world
// coordinates: local + origin) or a COLMAP model directory (text or binary).
struct CameraPoses {
  std::map<std::string, Rigid3> cam_from_world;
  double scene_radius = 0.0;  // a bundle's scene radius; 0 for a COLMAP model
};
CameraPoses ReadCameraPoses(const std::filesystem::path& bundle_or_model);

// `ulr eval BUNDLE --poses REFERENCE`: errors relative to the scene radius (the
// reference bundle's, else the model bundle's carried through the similarity; 0:
// reference units).
std::string FormatPoseComparison(const PoseComparison& comparison, double reference_radius);

}  // namespace ulr
