#include "io/colmap/colmap_model.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/core/error.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class ColmapModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device random;
    dir_ = fs::temp_directory_path() /
           StrCat("ulr_colmap_", info->name(), "_", random(), "_", random());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path dir_;
};

std::vector<double> ParamsFor(CameraModelId model) {
  switch (model) {
    case CameraModelId::kSimplePinhole: return {500.0, 320.0, 240.0};
    case CameraModelId::kPinhole: return {510.0, 505.0, 321.5, 239.25};
    case CameraModelId::kSimpleRadial: return {500.0, 320.0, 240.0, -0.08};
    case CameraModelId::kRadial: return {500.0, 320.0, 240.0, -0.1, 0.02};
    case CameraModelId::kOpenCV: return {510.0, 505.0, 321.0, 239.0, -0.12, 0.03, 0.001, -0.0015};
    case CameraModelId::kOpenCVFisheye:
      return {300.0, 301.0, 320.0, 240.0, 0.05, -0.01, 0.002, -0.0005};
    case CameraModelId::kFullOpenCV:
      return {510.0, 505.0, 321.0, 239.0, -0.2, 0.05, 0.001, -0.001, 0.01, -0.1, 0.02, 0.005};
    case CameraModelId::kFOV: return {400.0, 402.0, 320.0, 240.0, 0.9};
    case CameraModelId::kSimpleRadialFisheye: return {300.0, 320.0, 240.0, 0.03};
    case CameraModelId::kRadialFisheye: return {300.0, 320.0, 240.0, 0.03, -0.005};
    case CameraModelId::kThinPrismFisheye:
      return {300.0, 301.0, 320.0, 240.0, 0.03, -0.005, 0.001, -0.001, 0.0005, -0.0001, 0.001,
              -0.0008};
  }
  return {};
}

// One camera of every model, images with and without observations, points with
// tracks; numbers chosen to stress formatting (thirds, tiny, huge, subnormal,
// negative zero, large ids).
ColmapModel MakeModel() {
  ColmapModel model;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<uint32_t> camera_ids;
  for (const CameraModelId model_id : AllCameraModels()) {
    ColmapCamera camera;
    camera.camera_id = 3 * static_cast<uint32_t>(model_id) + 1;
    camera.intrinsics.model = model_id;
    camera.intrinsics.width = 640 + static_cast<int>(model_id);
    camera.intrinsics.height = 480;
    camera.intrinsics.params = ParamsFor(model_id);
    camera.intrinsics.params[0] += 1.0 / 3.0;  // not a short decimal
    model.cameras[camera.camera_id] = camera;
    camera_ids.push_back(camera.camera_id);
  }
  ColmapCamera big_id = model.cameras.begin()->second;
  big_id.camera_id = 4000000000u;
  model.cameras[big_id.camera_id] = big_id;
  camera_ids.push_back(big_id.camera_id);

  for (uint32_t i = 0; i < 6; ++i) {
    ColmapImage image;
    image.image_id = 7 + 5 * i;
    const Eigen::Vector3d axis(uniform(rng), uniform(rng), uniform(rng));
    image.cam_from_world_rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(2.5 * uniform(rng), axis.normalized()));
    image.cam_from_world_translation = {uniform(rng) * 10.0, uniform(rng) * 1e-7,
                                        uniform(rng) * 1e6};
    image.camera_id = camera_ids[(i * 5) % camera_ids.size()];
    image.name = StrCat("frames/cam_", i, "/IMG_", 1000 + i, ".JPG");
    if (i != 2 && i != 5) {  // images 2 and 5 keep no observations at all
      for (uint32_t p = 0; p < 5 + i; ++p) {
        ColmapPoint2D point;
        point.xy = {640.0 * (uniform(rng) + 1.0) / 2.0, 480.0 * (uniform(rng) + 1.0) / 2.0};
        point.point3D_id = kInvalidPoint3DId;
        image.points2D.push_back(point);
      }
    }
    model.images[image.image_id] = image;
  }
  model.images.begin()->second.cam_from_world_translation = {-0.0, 4.9e-324, 1e300};
  model.images.begin()->second.points2D[0].xy = {0.5, 0.1};

  uint64_t next_id = 1;
  for (int p = 0; p < 12; ++p) {
    ColmapPoint3D point;
    point.point3D_id = p == 11 ? (uint64_t{1} << 40) + 3 : next_id++;
    point.xyz = {uniform(rng) * 100.0, uniform(rng), uniform(rng) / 3.0};
    point.rgb = {static_cast<uint8_t>(p * 20), 255, static_cast<uint8_t>(p)};
    point.error = p == 3 ? -1.0 : std::abs(uniform(rng));
    // Attach to a few observations that are still free.
    for (auto& [image_id, image] : model.images) {
      if (point.track.size() >= 3) break;
      for (uint32_t idx = 0; idx < image.points2D.size(); ++idx) {
        if (image.points2D[idx].point3D_id == kInvalidPoint3DId && (idx + p) % 2 == 0) {
          image.points2D[idx].point3D_id = point.point3D_id;
          point.track.push_back({image_id, idx});
          break;
        }
      }
    }
    if (p == 7) point.track.clear();  // a point with an empty track is legal
    model.points3D[point.point3D_id] = point;
  }
  return model;
}

void ExpectModelsEqual(const ColmapModel& a, const ColmapModel& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (const auto& [id, camera] : a.cameras) {
    ASSERT_TRUE(b.cameras.contains(id)) << "camera " << id;
    const ColmapCamera& other = b.cameras.at(id);
    EXPECT_EQ(other.camera_id, camera.camera_id);
    EXPECT_EQ(other.intrinsics.model, camera.intrinsics.model) << "camera " << id;
    EXPECT_EQ(other.intrinsics.width, camera.intrinsics.width);
    EXPECT_EQ(other.intrinsics.height, camera.intrinsics.height);
    EXPECT_EQ(other.intrinsics.params, camera.intrinsics.params) << "camera " << id;
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (const auto& [id, image] : a.images) {
    ASSERT_TRUE(b.images.contains(id)) << "image " << id;
    const ColmapImage& other = b.images.at(id);
    EXPECT_EQ(other.image_id, image.image_id);
    EXPECT_EQ(other.cam_from_world_rotation.coeffs(), image.cam_from_world_rotation.coeffs())
        << "image " << id;
    EXPECT_EQ(other.cam_from_world_translation, image.cam_from_world_translation)
        << "image " << id;
    // Bitwise too: -0.0 == 0.0 would hide a lost sign.
    EXPECT_EQ(std::signbit(other.cam_from_world_translation.x()),
              std::signbit(image.cam_from_world_translation.x()));
    EXPECT_EQ(other.camera_id, image.camera_id);
    EXPECT_EQ(other.name, image.name);
    ASSERT_EQ(other.points2D.size(), image.points2D.size()) << "image " << id;
    for (size_t i = 0; i < image.points2D.size(); ++i) {
      EXPECT_EQ(other.points2D[i].xy, image.points2D[i].xy) << "image " << id << " point " << i;
      EXPECT_EQ(other.points2D[i].point3D_id, image.points2D[i].point3D_id);
    }
  }
  ASSERT_EQ(a.points3D.size(), b.points3D.size());
  for (const auto& [id, point] : a.points3D) {
    ASSERT_TRUE(b.points3D.contains(id)) << "point3D " << id;
    const ColmapPoint3D& other = b.points3D.at(id);
    EXPECT_EQ(other.point3D_id, point.point3D_id);
    EXPECT_EQ(other.xyz, point.xyz) << "point3D " << id;
    EXPECT_EQ(other.rgb, point.rgb);
    EXPECT_EQ(other.error, point.error);
    ASSERT_EQ(other.track.size(), point.track.size()) << "point3D " << id;
    for (size_t i = 0; i < point.track.size(); ++i) {
      EXPECT_EQ(other.track[i].image_id, point.track[i].image_id);
      EXPECT_EQ(other.track[i].point2D_idx, point.track[i].point2D_idx);
    }
  }
}

using testkit::ReadText;
using testkit::WriteText;

// Runs `read`, expecting ulr::Error whose message names `file` and contains `needle`.
template <typename Fn>
void ExpectErrorMentions(Fn read, const std::string& file, const std::string& needle) {
  try {
    read();
    ADD_FAILURE() << "expected ulr::Error mentioning " << file << " and " << needle;
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
  }
}

const char* const kCamerasHeader =
    "# Camera list with one line of data per camera:\n"
    "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";

TEST(ColmapImagePose, SetThenReadBackIsTheSamePose) {
  const Rigid3 pose{Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix(),
                    Eigen::Vector3d(0.3, -7.0, 12.5)};
  ColmapImage image;
  image.SetCamFromWorld(pose);
  const Rigid3 back = image.CamFromWorld();
  EXPECT_LT((back.rotation - pose.rotation).norm(), 1e-14);
  EXPECT_EQ(back.translation, pose.translation);
  EXPECT_NEAR(image.cam_from_world_rotation.norm(), 1.0, 1e-15);
}

TEST_F(ColmapModelTest, BinaryRoundTripIsExact) {
  const ColmapModel model = MakeModel();
  WriteColmapBinary(model, dir_ / "sparse" / "0");  // creates missing directories
  ExpectModelsEqual(model, ReadColmapBinary(dir_ / "sparse" / "0"));
  ExpectModelsEqual(model, ReadColmapModel(dir_ / "sparse" / "0"));
}

TEST_F(ColmapModelTest, TextRoundTripIsExact) {
  const ColmapModel model = MakeModel();
  WriteColmapText(model, dir_);
  ExpectModelsEqual(model, ReadColmapText(dir_));
  ExpectModelsEqual(model, ReadColmapModel(dir_));
}

TEST_F(ColmapModelTest, CrossFormatTextThenBinary) {
  const ColmapModel model = MakeModel();
  WriteColmapText(model, dir_ / "txt");
  const ColmapModel from_text = ReadColmapText(dir_ / "txt");
  WriteColmapBinary(from_text, dir_ / "bin");
  const ColmapModel from_binary = ReadColmapBinary(dir_ / "bin");
  ExpectModelsEqual(model, from_binary);
  // And back to text: the same bytes as the first text write.
  WriteColmapText(from_binary, dir_ / "txt2");
  for (const char* name : {"cameras.txt", "images.txt", "points3D.txt"}) {
    EXPECT_EQ(ReadText(dir_ / "txt" / name), ReadText(dir_ / "txt2" / name)) << name;
  }
}

TEST_F(ColmapModelTest, ReadColmapModelPrefersBinary) {
  ColmapModel text_model = MakeModel();
  ColmapModel binary_model = MakeModel();
  binary_model.images.begin()->second.name = "binary.png";
  WriteColmapText(text_model, dir_);
  WriteColmapBinary(binary_model, dir_);
  EXPECT_EQ(ReadColmapModel(dir_).images.begin()->second.name, "binary.png");
  fs::remove(dir_ / "cameras.bin");
  EXPECT_EQ(ReadColmapModel(dir_).images.begin()->second.name,
            text_model.images.begin()->second.name);
}

TEST_F(ColmapModelTest, TextLayoutFollowsColmap) {
  const ColmapModel model = MakeModel();
  WriteColmapText(model, dir_);
  const std::string images = ReadText(dir_ / "images.txt");
  EXPECT_EQ(images.rfind("# Image list with two lines of data per image:\n", 0), 0u);
  EXPECT_EQ(ReadText(dir_ / "cameras.txt").rfind(kCamerasHeader, 0), 0u);
  EXPECT_NE(ReadText(dir_ / "points3D.txt").find("# Number of points: 12, mean track length: "),
            std::string::npos);

  // Two data lines per image, the second present (empty) when there are no points.
  std::istringstream lines(images);
  std::string line;
  std::vector<std::string> data;
  while (std::getline(lines, line)) {
    if (line.rfind('#', 0) == 0) continue;
    EXPECT_EQ(line.find("  "), std::string::npos) << line;
    EXPECT_TRUE(line.empty() || line.back() != ' ') << line;
    data.push_back(line);
  }
  ASSERT_EQ(data.size(), 2 * model.images.size());
  size_t index = 0;
  for (const auto& [id, image] : model.images) {
    EXPECT_EQ(data[2 * index].rfind(StrCat(id, " "), 0), 0u) << data[2 * index];
    if (image.points2D.empty()) {
      EXPECT_EQ(data[2 * index + 1], "");
    }
    ++index;
  }
  EXPECT_NE(images.find(" -1"), std::string::npos);  // unmatched observations
  // Quaternion w first: the first image's line carries its w right after the id.
  const ColmapImage& first = model.images.begin()->second;
  std::istringstream first_line(data[0]);
  uint32_t id = 0;
  double qw = 0.0;
  first_line >> id >> qw;
  EXPECT_EQ(qw, first.cam_from_world_rotation.w());
}

TEST_F(ColmapModelTest, TextNumbersSurviveColmapsLongDoubleParsing) {
  // COLMAP 3.8 reads numbers with std::stold and narrows to double. The shortest
  // decimal for this double ("-4.209293849898883") comes back 1 ulp off that way;
  // 17 significant digits do not.
  ColmapModel model = MakeModel();
  const double tricky = -4.2092938498988834;
  model.points3D.begin()->second.xyz.x() = tricky;
  WriteColmapText(model, dir_);
  std::istringstream lines(ReadText(dir_ / "points3D.txt"));
  std::string line;
  while (std::getline(lines, line) && line.rfind('#', 0) == 0) {
  }
  std::istringstream fields(line);
  std::string id, x;
  fields >> id >> x;
  EXPECT_EQ(static_cast<double>(std::stold(x)), tricky) << x;
}

TEST_F(ColmapModelTest, BinaryLayoutMatchesColmap) {
  ColmapModel model;
  model.cameras[5] = {5, {CameraModelId::kSimpleRadial, 640, 480, {500.0, 320.0, 240.0, 0.25}}};
  ColmapImage image;
  image.image_id = 9;
  image.cam_from_world_rotation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);  // w, x, y, z
  image.cam_from_world_translation = {1.0, 2.0, 3.0};
  image.camera_id = 5;
  image.name = "a.png";
  image.points2D = {{{10.0, 20.0}, 77}, {{30.0, 40.0}, kInvalidPoint3DId}};
  model.images[9] = image;
  model.points3D[77] = {77, {0.5, 0.25, 2.0}, {1, 2, 3}, 0.125, {{9, 0}}};
  WriteColmapBinary(model, dir_);

  auto u64_at = [](const std::string& bytes, size_t offset) {
    uint64_t value = 0;
    for (int i = 7; i >= 0; --i) value = (value << 8) | static_cast<uint8_t>(bytes[offset + i]);
    return value;
  };
  auto u32_at = [](const std::string& bytes, size_t offset) {
    uint32_t value = 0;
    for (int i = 3; i >= 0; --i) value = (value << 8) | static_cast<uint8_t>(bytes[offset + i]);
    return value;
  };
  auto f64_at = [&](const std::string& bytes, size_t offset) {
    const uint64_t bits = u64_at(bytes, offset);
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  };

  const std::string cameras = ReadText(dir_ / "cameras.bin");
  ASSERT_EQ(cameras.size(), 8u + 4 + 4 + 8 + 8 + 4 * 8);
  EXPECT_EQ(u64_at(cameras, 0), 1u);
  EXPECT_EQ(u32_at(cameras, 8), 5u);
  EXPECT_EQ(u32_at(cameras, 12), 2u);  // SIMPLE_RADIAL
  EXPECT_EQ(u64_at(cameras, 16), 640u);
  EXPECT_EQ(u64_at(cameras, 24), 480u);
  EXPECT_EQ(f64_at(cameras, 32), 500.0);
  EXPECT_EQ(f64_at(cameras, 56), 0.25);

  const std::string images = ReadText(dir_ / "images.bin");
  ASSERT_EQ(images.size(), 8u + 4 + 4 * 8 + 3 * 8 + 4 + 6 + 8 + 2 * 24);
  EXPECT_EQ(u64_at(images, 0), 1u);
  EXPECT_EQ(u32_at(images, 8), 9u);
  EXPECT_EQ(f64_at(images, 12), 0.5);   // qw
  EXPECT_EQ(f64_at(images, 28), -0.5);  // qy
  EXPECT_EQ(f64_at(images, 44), 1.0);   // tx
  EXPECT_EQ(u32_at(images, 68), 5u);    // camera_id
  EXPECT_EQ(images.substr(72, 6), std::string("a.png\0", 6));
  EXPECT_EQ(u64_at(images, 78), 2u);
  EXPECT_EQ(f64_at(images, 86), 10.0);
  EXPECT_EQ(u64_at(images, 102), 77u);
  EXPECT_EQ(u64_at(images, 126), kInvalidPoint3DId);

  const std::string points = ReadText(dir_ / "points3D.bin");
  ASSERT_EQ(points.size(), 8u + 8 + 3 * 8 + 3 + 8 + 8 + 8);
  EXPECT_EQ(u64_at(points, 8), 77u);
  EXPECT_EQ(f64_at(points, 32), 2.0);  // z
  EXPECT_EQ(static_cast<uint8_t>(points[40]), 1u);
  EXPECT_EQ(static_cast<uint8_t>(points[42]), 3u);
  EXPECT_EQ(f64_at(points, 43), 0.125);
  EXPECT_EQ(u64_at(points, 51), 1u);
  EXPECT_EQ(u32_at(points, 59), 9u);
  EXPECT_EQ(u32_at(points, 63), 0u);
}

TEST_F(ColmapModelTest, ReaderToleratesCrlfCommentsAndWhitespace) {
  WriteText(dir_ / "cameras.txt",
            "# comment\r\n\r\n1 PINHOLE 640 480 500 501 320 240   \r\n\t\r\n"
            "2 SIMPLE_RADIAL 100 50 +80 50 25 -0.01\r\n");
  WriteText(dir_ / "images.txt",
            "# header\r\n"
            "3 1 0 0 0 0.5 -1 2 1 left.png \r\n"
            "10.5 20.25 -1 30 40 8\r\n"
            "# between images\r\n"
            "\r\n"
            "4 0.7071067811865476 0 0.7071067811865476 0 0 0 0 2 right.png\r\n"
            "\r\n");
  WriteText(dir_ / "points3D.txt", "8 1 2 3 255 128 0 0.75 3 1\r\n");
  const ColmapModel model = ReadColmapText(dir_);
  ASSERT_EQ(model.cameras.size(), 2u);
  EXPECT_EQ(model.cameras.at(1).intrinsics.params, (std::vector<double>{500, 501, 320, 240}));
  EXPECT_EQ(model.cameras.at(2).intrinsics.params, (std::vector<double>{80, 50, 25, -0.01}));
  ASSERT_EQ(model.images.size(), 2u);
  const ColmapImage& left = model.images.at(3);
  EXPECT_EQ(left.name, "left.png");
  EXPECT_EQ(left.cam_from_world_translation, Eigen::Vector3d(0.5, -1, 2));
  ASSERT_EQ(left.points2D.size(), 2u);
  EXPECT_EQ(left.points2D[0].xy, Eigen::Vector2d(10.5, 20.25));
  EXPECT_EQ(left.points2D[0].point3D_id, kInvalidPoint3DId);
  EXPECT_EQ(left.points2D[1].point3D_id, 8u);
  EXPECT_TRUE(model.images.at(4).points2D.empty());
  EXPECT_EQ(model.images.at(4).name, "right.png");
  ASSERT_EQ(model.points3D.size(), 1u);
  EXPECT_EQ(model.points3D.at(8).rgb, (std::array<uint8_t, 3>{255, 128, 0}));
  EXPECT_EQ(model.points3D.at(8).track.size(), 1u);
  EXPECT_EQ(model.points3D.at(8).track[0].point2D_idx, 1u);
}

TEST_F(ColmapModelTest, Points3DFileIsOptional) {
  ColmapModel model = MakeModel();
  WriteColmapText(model, dir_ / "txt");
  WriteColmapBinary(model, dir_ / "bin");
  fs::remove(dir_ / "txt" / "points3D.txt");
  fs::remove(dir_ / "bin" / "points3D.bin");
  EXPECT_TRUE(ReadColmapModel(dir_ / "txt").points3D.empty());
  EXPECT_TRUE(ReadColmapModel(dir_ / "bin").points3D.empty());
  EXPECT_EQ(ReadColmapModel(dir_ / "bin").images.size(), model.images.size());
}

TEST_F(ColmapModelTest, CamFromWorldNormalizesTheQuaternion) {
  ColmapImage image;
  const Eigen::Quaterniond unit(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  image.cam_from_world_rotation = Eigen::Quaterniond(2.0 * unit.coeffs());
  image.cam_from_world_translation = {1.0, -2.0, 0.5};
  const Rigid3 cam_from_world = image.CamFromWorld();
  EXPECT_LT((cam_from_world.rotation - unit.toRotationMatrix()).norm(), 1e-15);
  EXPECT_EQ(cam_from_world.translation, image.cam_from_world_translation);
  // Camera centre -R^T t, COLMAP's ProjectionCenter.
  EXPECT_LT((CameraCenter(cam_from_world) +
             unit.toRotationMatrix().transpose() * image.cam_from_world_translation)
                .norm(),
            1e-14);
}

// Errors.

TEST_F(ColmapModelTest, MissingCamerasFile) {
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "cameras.bin", "not found");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "cameras.txt", "not found");
  ExpectErrorMentions([&] { ReadColmapBinary(dir_); }, "cameras.bin", "not found");
  ExpectErrorMentions([&] { ReadColmapModel(dir_ / "nope"); }, "nope", "not a directory");
  // Cameras present, images missing.
  WriteText(dir_ / "cameras.txt", "1 PINHOLE 640 480 500 500 320 240\n");
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "images.txt", "not found");
}

TEST_F(ColmapModelTest, UnknownModelName) {
  WriteText(dir_ / "cameras.txt", std::string(kCamerasHeader) + "1 SUPER_CAMERA 640 480 1 2 3\n");
  WriteText(dir_ / "images.txt", "");
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "cameras.txt", "line 3: MODEL");
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "cameras.txt", "SUPER_CAMERA");
}

TEST_F(ColmapModelTest, UnknownModelIdInBinary) {
  WriteColmapBinary(MakeModel(), dir_);
  std::string bytes = ReadText(dir_ / "cameras.bin");
  bytes[12] = 11;  // first camera's model id
  WriteText(dir_ / "cameras.bin", bytes);
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "cameras.bin", "unknown camera model id 11");
}

TEST_F(ColmapModelTest, WrongParamCount) {
  WriteText(dir_ / "cameras.txt", "1 PINHOLE 640 480 500 500 320\n");
  WriteText(dir_ / "images.txt", "");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "cameras.txt", "needs 4 params, got 3");
  WriteText(dir_ / "cameras.txt", "1 SIMPLE_PINHOLE 640 480 500 320 240 0.1\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "cameras.txt", "needs 3 params, got 4");
}

TEST_F(ColmapModelTest, TruncatedBinaryAtEveryLength) {
  // Every proper prefix of every file must be rejected with the file's name, and
  // never crash or allocate wildly.
  const ColmapModel model = MakeModel();
  WriteColmapBinary(model, dir_ / "good");
  const fs::path bad = dir_ / "bad";
  for (const char* name : {"cameras.bin", "images.bin", "points3D.bin"}) {
    WriteColmapBinary(model, bad);  // the other two files intact
    const uintmax_t size = fs::file_size(bad / name);
    ASSERT_GT(size, 8u);
    for (uintmax_t length = size; length-- > 0;) {
      fs::resize_file(bad / name, length);  // shrinking in place: one syscall per length
      try {
        ReadColmapBinary(bad);
        ADD_FAILURE() << name << " truncated to " << length << " bytes was accepted";
      } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
      }
    }
  }
  // Trailing garbage is an error too: the counts must account for every byte.
  WriteText(dir_ / "good" / "images.bin", ReadText(dir_ / "good" / "images.bin") + "xyz");
  ExpectErrorMentions([&] { ReadColmapBinary(dir_ / "good"); }, "images.bin", "unexpected bytes");
}

TEST_F(ColmapModelTest, AbsurdBinaryCountIsRejectedBeforeAllocating) {
  WriteColmapBinary(MakeModel(), dir_);
  std::string bytes = ReadText(dir_ / "points3D.bin");
  const uint64_t huge = uint64_t{1} << 60;
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((huge >> (8 * i)) & 0xFF);
  WriteText(dir_ / "points3D.bin", bytes);
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "points3D.bin", "byte offset 0");
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "points3D.bin", "count 1152921504606846976");

  // Same for a nested count (the first image's points2D).
  WriteColmapBinary(MakeModel(), dir_);
  std::string images = ReadText(dir_ / "images.bin");
  const size_t name_end = images.find('\0', 8 + 4 + 56 + 4);
  for (int i = 0; i < 8; ++i) images[name_end + 1 + i] = static_cast<char>(0xFF);
  WriteText(dir_ / "images.bin", images);
  ExpectErrorMentions([&] { ReadColmapModel(dir_); }, "images.bin", "image record 0");
}

TEST_F(ColmapModelTest, ImageWithUnknownCameraId) {
  ColmapModel model = MakeModel();
  WriteColmapText(model, dir_ / "txt");
  WriteColmapBinary(model, dir_ / "bin");
  // Drop the camera the first image uses from the written cameras files.
  const uint32_t camera_id = model.images.begin()->second.camera_id;
  ColmapModel without = model;
  without.cameras.erase(camera_id);
  without.images.clear();
  without.points3D.clear();
  WriteColmapText(without, dir_ / "cams_txt");
  WriteColmapBinary(without, dir_ / "cams_bin");
  fs::copy_file(dir_ / "cams_txt" / "cameras.txt", dir_ / "txt" / "cameras.txt",
                fs::copy_options::overwrite_existing);
  fs::copy_file(dir_ / "cams_bin" / "cameras.bin", dir_ / "bin" / "cameras.bin",
                fs::copy_options::overwrite_existing);
  const std::string needle = StrCat("unknown camera id ", camera_id);
  ExpectErrorMentions([&] { ReadColmapModel(dir_ / "txt"); }, "images.txt", needle);
  ExpectErrorMentions([&] { ReadColmapModel(dir_ / "txt"); }, "images.txt", "line 5");
  ExpectErrorMentions([&] { ReadColmapModel(dir_ / "bin"); }, "images.bin", needle);
  ExpectErrorMentions([&] { ReadColmapModel(dir_ / "bin"); }, "images.bin", "image record 0");
  // The writers refuse to produce such a model in the first place.
  model.images.begin()->second.camera_id = 999;
  ExpectErrorMentions([&] { WriteColmapBinary(model, dir_ / "w"); }, "images.bin",
                      "unknown camera id 999");
}

TEST_F(ColmapModelTest, GarbageNumberInText) {
  WriteText(dir_ / "cameras.txt", "1 PINHOLE 640 480 500 500 320 240\n");
  WriteText(dir_ / "images.txt", "1 0.5x 0.5 0.5 0.5 0 0 0 1 a.png\n\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "line 1: QW");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "\"0.5x\"");

  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 a.png\n1 2 -1 3 4\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "line 2: POINTS2D");

  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 a.png\n1 2 abc\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "POINTS2D[0].POINT3D_ID");

  WriteText(dir_ / "images.txt", "1 1 0 0 0 nan 0 0 1 a.png\n\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "finite");

  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 a.png\n\n");
  WriteText(dir_ / "points3D.txt", "5 1 2 3 256 0 0 0.5\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "points3D.txt", "line 1: R");

  WriteText(dir_ / "points3D.txt", "5 1 2 3 0 0 0 0.5 1\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "points3D.txt", "got 9 fields");

  WriteText(dir_ / "cameras.txt", "1 PINHOLE 640 4x80 500 500 320 240\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "cameras.txt", "line 1: HEIGHT");

  WriteText(dir_ / "cameras.txt", "-1 PINHOLE 640 480 500 500 320 240\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "cameras.txt", "CAMERA_ID");
}

TEST_F(ColmapModelTest, StructuralTextErrors) {
  WriteText(dir_ / "cameras.txt", "1 PINHOLE 640 480 500 500 320 240\n");
  // Last image lacks its points line.
  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 a.png\n\n2 1 0 0 0 0 0 0 1 b.png\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "no second (POINTS2D) line");
  // A name with a space is not representable.
  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 my photo.png\n\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "whitespace");
  // Duplicate ids.
  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 a.png\n\n1 1 0 0 0 0 0 0 1 b.png\n\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "images.txt", "duplicate image id 1");
  // Tracks must point at existing observations.
  WriteText(dir_ / "images.txt", "1 1 0 0 0 0 0 0 1 a.png\n10 20 5\n");
  WriteText(dir_ / "points3D.txt", "5 1 2 3 0 0 0 0.5 1 0 2 0\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "points3D.txt", "unknown image id 2");
  WriteText(dir_ / "points3D.txt", "5 1 2 3 0 0 0 0.5 1 1\n");
  ExpectErrorMentions([&] { ReadColmapText(dir_); }, "points3D.txt", "POINT2D_IDX 1 out of range");
}

TEST_F(ColmapModelTest, WritersRejectUnrepresentableModels) {
  ColmapModel model = MakeModel();
  model.images.begin()->second.name = "with space.png";
  ExpectErrorMentions([&] { WriteColmapText(model, dir_ / "t"); }, "images.txt", "whitespace");
  EXPECT_FALSE(fs::exists(dir_ / "t" / "cameras.txt"));  // nothing half-written
  WriteColmapBinary(model, dir_ / "b");  // binary stores any name without NUL
  EXPECT_EQ(ReadColmapBinary(dir_ / "b").images.begin()->second.name, "with space.png");

  model = MakeModel();
  model.cameras.begin()->second.intrinsics.params.pop_back();
  ExpectErrorMentions([&] { WriteColmapBinary(model, dir_ / "b2"); }, "cameras.bin", "params");

  model = MakeModel();
  model.points3D.begin()->second.track.push_back({12345, 0});
  ExpectErrorMentions([&] { WriteColmapText(model, dir_ / "t2"); }, "points3D.txt",
                      "unknown image id 12345");
}

}  // namespace
}  // namespace ulr
