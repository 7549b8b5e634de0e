// The lumigraph bundle: cameras + proxy mesh + undistorted photos, in one directory.
// Format specification: docs/bundle-format.md. Every stage writes it, the renderer reads it.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/geometry/mesh.h"
#include "io/geometry/pinhole_camera.h"
#include "io/geometry/rigid3.h"
#include "io/geometry/scene_frame.h"

namespace ulr {

inline constexpr int kBundleFormatVersion = 1;
inline constexpr const char* kBundleFileName = "bundle.json";

struct BundleView {
  std::string name;               // unique within the bundle, e.g. the photo's file stem
  std::filesystem::path image;    // relative to the bundle directory
  std::filesystem::path mask;     // relative; empty when the view has no mask
  PinholeCamera camera;           // undistorted intrinsics and image size
  Rigid3 cam_from_local;          // pose in the bundle's re-centred local frame
  // The photo's appearance: a linear-light gain per channel (R, G, B) that brings it to
  // the colour the views agree on (exposure: R = G = B), applied where its layer is made.
  // All 1 (the default, and what a bundle without the field means): as taken.
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();
};

// The range a view's gain may take: a photo 10 stops off is not one to correct.
inline constexpr double kMinViewGain = 1.0 / 1024.0;
inline constexpr double kMaxViewGain = 1024.0;

// Which command made the bundle, from what, with which tools.
struct Provenance {
  std::string command;                        // e.g. "ulr synth"
  std::string ulr_version;
  std::vector<std::string> inputs;            // input files or folders, as given
  std::map<std::string, std::string> versions;  // tool -> version (colmap, opencv, ...)
  std::string options_json;                   // the command's options, serialized JSON
};

struct Bundle {
  // world = local + origin. Georeferenced coordinates (~1e6 m) lose millimetres in float;
  // everything in the bundle is stored re-centred, the offset kept here in double.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  SceneFrame scene;
  std::filesystem::path mesh_file = "mesh.ply";  // relative to the bundle directory
  TriangleMesh mesh;                             // local frame
  std::vector<BundleView> views;                 // the blend set
  std::vector<BundleView> heldout_views;         // registered but kept out of the blend, for eval
  Provenance provenance;
};

// Reads and validates a bundle directory: every image present and of its stated size,
// poses finite and orthonormal, focal lengths positive, a mesh with faces, a known
// version. Throws ulr::Error naming the file and field on the first problem.
Bundle ReadBundle(const std::filesystem::path& directory);

// Writes bundle.json and the mesh into `directory` (normally an AtomicDirectory's
// staging path). The images the views name must already be there; the bundle is
// validated exactly as ReadBundle would, so nothing invalid is ever written.
void WriteBundle(const Bundle& bundle, const std::filesystem::path& directory);

// Rewrites bundle.json alone, atomically, validated as WriteBundle validates it: for a
// change to the views' fields (their gains) in a bundle whose images and mesh file are
// there already and stay untouched.
void WriteBundleJson(const Bundle& bundle, const std::filesystem::path& directory);

// Positive size and focal lengths, finite principal point, an orthonormal rotation
// (det +1) and a finite translation; `field` names the camera in errors.
void CheckCameraAndPose(const PinholeCamera& camera, const Rigid3& cam_from_local,
                        const std::filesystem::path& json_file, const std::string& field);

// The checks ReadBundle applies to one view; `field` names it in errors ("views[3]").
void CheckView(const BundleView& view, const std::filesystem::path& directory,
               const std::filesystem::path& json_file, const std::string& field);

// Largest |R^T R - I| entry for which a rotation still counts as orthonormal.
inline constexpr double kRotationTolerance = 1e-6;

}  // namespace ulr
