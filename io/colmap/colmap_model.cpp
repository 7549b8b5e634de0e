#include "io/colmap/colmap_model.h"

#include <cmath>
#include <system_error>

#include "io/colmap/colmap_checks.h"
#include "io/core/error.h"

namespace ulr {
namespace fs = std::filesystem;

Rigid3 ColmapImage::CamFromWorld() const {
  Rigid3 cam_from_world;
  cam_from_world.rotation = cam_from_world_rotation.normalized().toRotationMatrix();
  cam_from_world.translation = cam_from_world_translation;
  return cam_from_world;
}

void ColmapImage::SetCamFromWorld(const Rigid3& cam_from_world) {
  cam_from_world_rotation = Eigen::Quaterniond(cam_from_world.rotation);
  cam_from_world_translation = cam_from_world.translation;
}

ColmapModel ReadColmapModel(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    ThrowIn(dir, "not a directory (expected a COLMAP sparse model folder)");
  }
  // Binary first: it is what COLMAP's mapper writes, and it is exact.
  if (fs::exists(dir / "cameras.bin", ec)) return ReadColmapBinary(dir);
  if (fs::exists(dir / "cameras.txt", ec)) return ReadColmapText(dir);
  ThrowIn(dir / "cameras.bin", "file not found (and no cameras.txt either)");
}

namespace colmap_internal {
namespace {

bool HasWhitespace(std::string_view text) { return text.find_first_of(" \t\n\r\v\f") != std::string_view::npos; }

void CheckFinite(double value, const fs::path& file, const std::string& field) {
  if (!std::isfinite(value)) ThrowIn(file, field, StrCat("must be finite (got ", value, ")"));
}

void ValidateForWrite(const ColmapModel& model, const fs::path& dir, std::string_view extension) {
  const fs::path cameras_file = dir / StrCat("cameras", extension);
  const fs::path images_file = dir / StrCat("images", extension);
  const fs::path points_file = dir / StrCat("points3D", extension);
  const bool text = extension == ".txt";

  for (const auto& [camera_id, camera] : model.cameras) {
    const std::string field = StrCat("camera ", camera_id);
    if (camera.camera_id != camera_id) {
      ThrowIn(cameras_file, field, StrCat("map key differs from camera_id ", camera.camera_id));
    }
    CheckIntrinsics(camera.intrinsics, cameras_file, field);
  }
  for (const auto& [image_id, image] : model.images) {
    const std::string field = StrCat("image ", image_id);
    if (image.image_id != image_id) {
      ThrowIn(images_file, field, StrCat("map key differs from image_id ", image.image_id));
    }
    if (!model.cameras.contains(image.camera_id)) {
      ThrowIn(images_file, field, StrCat("unknown camera id ", image.camera_id));
    }
    if (image.name.empty()) ThrowIn(images_file, field, "empty name");
    if (text && HasWhitespace(image.name)) {
      ThrowIn(images_file, field,
              StrCat("name ", Quoted(image.name),
                     " contains whitespace, which the COLMAP text format cannot store"));
    }
    if (!text && image.name.find('\0') != std::string::npos) {
      ThrowIn(images_file, field, "name contains a NUL byte");
    }
    const Eigen::Vector4d q = image.cam_from_world_rotation.coeffs();
    for (int i = 0; i < 4; ++i) CheckFinite(q[i], images_file, StrCat(field, ": quaternion"));
    if (q.squaredNorm() == 0.0) ThrowIn(images_file, field, "zero quaternion");
    for (int i = 0; i < 3; ++i) {
      CheckFinite(image.cam_from_world_translation[i], images_file, StrCat(field, ": translation"));
    }
    for (size_t i = 0; i < image.points2D.size(); ++i) {
      CheckFinite(image.points2D[i].xy.x(), images_file, StrCat(field, ": points2D[", i, "]"));
      CheckFinite(image.points2D[i].xy.y(), images_file, StrCat(field, ": points2D[", i, "]"));
    }
  }
  for (const auto& [point3D_id, point] : model.points3D) {
    const std::string field = StrCat("point3D ", point3D_id);
    if (point.point3D_id != point3D_id) {
      ThrowIn(points_file, field, StrCat("map key differs from point3D_id ", point.point3D_id));
    }
    if (point3D_id == kInvalidPoint3DId) ThrowIn(points_file, field, "id is kInvalidPoint3DId");
    for (int i = 0; i < 3; ++i) CheckFinite(point.xyz[i], points_file, StrCat(field, ": xyz"));
    CheckFinite(point.error, points_file, StrCat(field, ": error"));
    CheckTrack(point, model.images, [&](std::string_view track_field, std::string_view what) {
      ThrowIn(points_file, StrCat(field, ": ", track_field), what);
    });
  }
}

}  // namespace

void PrepareModelWrite(const ColmapModel& model, const fs::path& dir, std::string_view extension) {
  ValidateForWrite(model, dir, extension);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) ThrowIn(dir, StrCat("cannot create directory: ", ec.message()));
}

}  // namespace colmap_internal
}  // namespace ulr
