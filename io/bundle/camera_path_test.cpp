#include "io/bundle/camera_path.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "io/core/error.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::ReadText;
using testkit::TempDir;
using testkit::WriteText;

std::vector<CameraPathFrame> OneFrame() {
  CameraPathFrame frame;
  frame.name = "frame_000";
  frame.camera = {64, 48, 60.0, 60.0, 32.0, 24.0};
  frame.cam_from_local.translation = Eigen::Vector3d(0, 0, 3);
  return {frame};
}

std::string CameraPathError(const fs::path& file) {
  try {
    ReadCameraPath(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CameraPath, RoundTripsAndRefusesHostileNumbersNamingTheFile) {
  TempDir tmp;
  const fs::path file = tmp / "path.json";
  WriteCameraPath(file, OneFrame());
  ASSERT_EQ(ReadCameraPath(file).size(), 1u);
  EXPECT_EQ(ReadCameraPath(file)[0].camera.width, 64);
  const std::string good = ReadText(file);
  // An integer past int is refused, not wrapped; a number past double's range and a
  // folder named like the file are errors naming it, not a library's text.
  WriteText(file, std::regex_replace(good, std::regex(R"("width": 64)"), R"("width": 4294967360)"));
  EXPECT_NE(CameraPathError(file).find("frames[0].width: out of range"), std::string::npos) << CameraPathError(file);
  WriteText(file, std::regex_replace(good, std::regex(R"("fx": [0-9.e]+)"), R"("fx": 1e999)"));
  EXPECT_NE(CameraPathError(file).find("path.json: malformed JSON"), std::string::npos) << CameraPathError(file);
  fs::remove(file);
  fs::create_directory(file);
  EXPECT_NE(CameraPathError(file).find("path.json: is not a file"), std::string::npos) << CameraPathError(file);
}

}  // namespace
}  // namespace ulr
