// COLMAP 3.8 sparse models (cameras, images, points3D), text and binary, read and
// write (colmap_text.cpp, colmap_binary.cpp). Layouts: COLMAP's doc/format.rst and
// src/base/reconstruction.cc.
//
// Values are kept as stored (e.g. quaternions are not renormalized) so that a
// read -> write round trip reproduces the file's numbers exactly.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "io/geometry/camera_model.h"
#include "io/geometry/rigid3.h"

namespace ulr {

// COLMAP's point3D_t is uint64 and marks "no 3D point" with its maximum; text
// files write it as -1.
inline constexpr uint64_t kInvalidPoint3DId = std::numeric_limits<uint64_t>::max();

struct ColmapCamera {
  uint32_t camera_id = 0;
  CameraIntrinsics intrinsics;
};

struct ColmapPoint2D {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // pixels, COLMAP convention
  uint64_t point3D_id = kInvalidPoint3DId;
};

struct ColmapImage {
  uint32_t image_id = 0;
  // Hamilton quaternion; files store it w first (QW QX QY QZ).
  Eigen::Quaterniond cam_from_world_rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d cam_from_world_translation = Eigen::Vector3d::Zero();
  uint32_t camera_id = 0;
  std::string name;
  std::vector<ColmapPoint2D> points2D;

  // Normalizes the quaternion (COLMAP does too when it reads a model).
  Rigid3 CamFromWorld() const;
  // Sets the pose from a rotation matrix and translation.
  void SetCamFromWorld(const Rigid3& cam_from_world);
};

struct ColmapTrackElement {
  uint32_t image_id = 0;
  uint32_t point2D_idx = 0;  // index into that image's points2D
};

struct ColmapPoint3D {
  uint64_t point3D_id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::array<uint8_t, 3> rgb = {0, 0, 0};
  double error = -1.0;  // mean reprojection error in pixels; COLMAP uses -1 for "unknown"
  std::vector<ColmapTrackElement> track;
};

// Ordered maps keep the written files deterministic (ascending ids).
struct ColmapModel {
  std::map<uint32_t, ColmapCamera> cameras;
  std::map<uint32_t, ColmapImage> images;
  std::map<uint64_t, ColmapPoint3D> points3D;
};

// Reads dir/{cameras,images,points3D}.bin when dir/cameras.bin exists, else the
// .txt files. Throws ulr::Error naming the file (with line number for text, byte
// offset and record index for binary) on anything missing, truncated or invalid.
ColmapModel ReadColmapModel(const std::filesystem::path& dir);

// cameras and images are required. points3D may be absent (a camera-only export
// is still a usable model for rendering): the model then has no points.
// Validated on read: camera params (CheckIntrinsics), unique ids, finite numbers,
// every image's camera id, every track element's image id and point2D index.
ColmapModel ReadColmapText(const std::filesystem::path& dir);
ColmapModel ReadColmapBinary(const std::filesystem::path& dir);

// Create dir if needed and (over)write the three files. Throw ulr::Error for models
// the format cannot represent (e.g. an image name with whitespace in text, or bad
// camera params), before writing anything.
void WriteColmapText(const ColmapModel& model, const std::filesystem::path& dir);
void WriteColmapBinary(const ColmapModel& model, const std::filesystem::path& dir);

}  // namespace ulr
