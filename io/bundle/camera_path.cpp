#include "io/bundle/camera_path.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/bundle/camera_json.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"

namespace ulr {
namespace {
constexpr const char* kFormat = "ulr-camera-path";
constexpr int kVersion = 1;
}  // namespace

std::vector<CameraPathFrame> ReadCameraPath(const std::filesystem::path& file) {
  const nlohmann::json root = ParseJsonFile(file, "cannot open camera path");
  const JsonReader in(file);
  if (in.String(root, "format", "") != kFormat) ThrowIn(file, "format", StrCat("expected \"", kFormat, "\""));
  if (in.Integer(root, "version", "") != kVersion) ThrowIn(file, "version", "unknown camera path version");
  const nlohmann::json& list = in.Member(root, "frames", "");
  if (!list.is_array() || list.empty()) ThrowIn(file, "frames", "expected a non-empty array");
  std::vector<CameraPathFrame> frames;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string field = StrCat("frames[", i, "]");
    const nlohmann::json& j = list[i];
    CameraPathFrame f;
    f.name = j.contains("name") ? in.String(j, "name", field) : StrCat("frame_", i);
    f.camera = ReadCameraJson(in, j, field);
    f.cam_from_local = ReadPoseJson(in, j, field);
    CheckCameraAndPose(f.camera, f.cam_from_local, file, field);
    frames.push_back(f);
  }
  return frames;
}

void WriteCameraPath(const std::filesystem::path& file, const std::vector<CameraPathFrame>& frames) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (size_t i = 0; i < frames.size(); ++i) {
    const CameraPathFrame& f = frames[i];
    CheckCameraAndPose(f.camera, f.cam_from_local, file, StrCat("frames[", i, "]"));
    nlohmann::ordered_json frame = {{"name", f.name}};
    AppendCameraJson(f.camera, f.cam_from_local, frame);
    list.push_back(std::move(frame));
  }
  WriteFileAtomically(file, nlohmann::ordered_json{{"format", kFormat}, {"version", kVersion}, {"frames", list}}.dump(2) +
                         "\n");
}

}  // namespace ulr
