// COLMAP's binary model format (cameras.bin, images.bin, points3D.bin), little-endian.
#include "io/colmap/colmap_model.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "io/colmap/colmap_checks.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using colmap_internal::CheckTrack;
using colmap_internal::Quoted;


// Reads little-endian values from an in-memory file with bounds checks; failures
// name the byte offset and the record being read.
class BinaryReader {
 public:
  explicit BinaryReader(fs::path file) : file_(std::move(file)), data_(ReadWholeFile(file_)) {}

  // Sets what Fail reports, without building strings on the hot path.
  void SetRecord(std::string_view kind, uint64_t index) {
    kind_ = kind;
    index_ = index;
    record_offset_ = offset_;
  }
  size_t record_offset() const { return record_offset_; }
  size_t Remaining() const { return data_.size() - offset_; }

  template <typename T>
  T Read(std::string_view field) {
    static_assert(std::is_arithmetic_v<T>);
    if (Remaining() < sizeof(T)) {
      Fail(field, StrCat("file truncated: needs ", sizeof(T), " bytes, ", Remaining(), " left"));
    }
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), data_.data() + offset_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
    T value;
    std::memcpy(&value, bytes.data(), sizeof(T));
    offset_ += sizeof(T);
    return value;
  }

  double ReadFinite(std::string_view field) {
    const double value = Read<double>(field);
    if (!std::isfinite(value)) {
      offset_ -= sizeof(double);  // report the value's own offset
      Fail(field, StrCat("must be finite (got ", value, ")"));
    }
    return value;
  }

  // A count followed by `count` items of at least `min_item_bytes` each: a count
  // the rest of the file cannot hold means corruption, caught before allocating.
  uint64_t ReadCount(std::string_view field, size_t min_item_bytes) {
    const uint64_t count = Read<uint64_t>(field);
    if (count > Remaining() / min_item_bytes) {
      offset_ -= sizeof(uint64_t);
      Fail(field, StrCat("count ", count, " needs at least ", min_item_bytes,
                         " bytes per item but only ", Remaining() - sizeof(uint64_t),
                         " bytes follow; file corrupt or truncated"));
    }
    return count;
  }

  std::string ReadNulTerminated(std::string_view field) {
    const size_t end = data_.find('\0', offset_);
    if (end == std::string::npos) Fail(field, "file truncated: string has no terminating NUL");
    std::string text = data_.substr(offset_, end - offset_);
    offset_ = end + 1;
    return text;
  }

  void ExpectEnd() {
    if (Remaining() != 0) {
      Fail("end", StrCat(Remaining(), " unexpected bytes after the last record"));
    }
  }

  [[noreturn]] void Fail(std::string_view field, std::string_view what) const {
    ThrowIn(file_, StrCat("byte offset ", offset_, ": ", Record(), ": ", field), what);
  }
  [[noreturn]] void FailRecord(std::string_view what) const {
    ThrowIn(file_, StrCat("byte offset ", record_offset_, ": ", Record()), what);
  }

 private:
  std::string Record() const { return kind_.empty() ? "header" : StrCat(kind_, " ", index_); }

  fs::path file_;
  std::string data_;
  size_t offset_ = 0;
  std::string_view kind_;  // empty while reading the leading count
  uint64_t index_ = 0;
  size_t record_offset_ = 0;
};

class BinaryWriter {
 public:
  template <typename T>
  void Write(T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), &value, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
    data_.append(bytes.data(), bytes.size());
  }
  void WriteNulTerminated(const std::string& text) {
    data_.append(text);
    data_.push_back('\0');
  }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

// Smallest possible record sizes, for the count guards.
constexpr size_t kMinCameraBytes = 4 + 4 + 8 + 8 + 3 * 8;  // SIMPLE_PINHOLE
constexpr size_t kMinImageBytes = 4 + 4 * 8 + 3 * 8 + 4 + 1 + 8;
constexpr size_t kPoint2DBytes = 8 + 8 + 8;
constexpr size_t kMinPoint3DBytes = 8 + 3 * 8 + 3 + 8 + 8;
constexpr size_t kTrackElementBytes = 4 + 4;

std::map<uint32_t, ColmapCamera> ReadCamerasBinary(const fs::path& file) {
  BinaryReader reader(file);
  std::map<uint32_t, ColmapCamera> cameras;
  const uint64_t count = reader.ReadCount("number of cameras", kMinCameraBytes);
  for (uint64_t i = 0; i < count; ++i) {
    reader.SetRecord("camera record", i);
    ColmapCamera camera;
    camera.camera_id = reader.Read<uint32_t>("camera_id");
    const int32_t model_id = reader.Read<int32_t>("model_id");
    const std::optional<CameraModelId> model = CameraModelFromInt(model_id);
    if (!model) reader.FailRecord(StrCat("unknown camera model id ", model_id));
    camera.intrinsics.model = *model;
    const uint64_t width = reader.Read<uint64_t>("width");
    const uint64_t height = reader.Read<uint64_t>("height");
    if (width == 0 || height == 0 || width > INT_MAX || height > INT_MAX) {
      reader.FailRecord(StrCat("image size ", width, " x ", height, " out of range"));
    }
    camera.intrinsics.width = static_cast<int>(width);
    camera.intrinsics.height = static_cast<int>(height);
    // The param count is implied by the model; the file does not store it.
    const int num_params = CameraModelNumParams(*model);
    for (int p = 0; p < num_params; ++p) {
      camera.intrinsics.params.push_back(reader.Read<double>("params"));
    }
    CheckIntrinsics(camera.intrinsics, file,
                    StrCat("byte offset ", reader.record_offset(), ": camera record ", i,
                           " (camera_id ", camera.camera_id, ")"));
    if (!cameras.emplace(camera.camera_id, camera).second) {
      reader.FailRecord(StrCat("duplicate camera id ", camera.camera_id));
    }
  }
  reader.ExpectEnd();
  return cameras;
}

std::map<uint32_t, ColmapImage> ReadImagesBinary(const fs::path& file,
                                                 const std::map<uint32_t, ColmapCamera>& cameras) {
  BinaryReader reader(file);
  std::map<uint32_t, ColmapImage> images;
  const uint64_t count = reader.ReadCount("number of images", kMinImageBytes);
  for (uint64_t i = 0; i < count; ++i) {
    reader.SetRecord("image record", i);
    ColmapImage image;
    image.image_id = reader.Read<uint32_t>("image_id");
    const double qw = reader.ReadFinite("qw");
    const double qx = reader.ReadFinite("qx");
    const double qy = reader.ReadFinite("qy");
    const double qz = reader.ReadFinite("qz");
    image.cam_from_world_rotation = Eigen::Quaterniond(qw, qx, qy, qz);
    if (image.cam_from_world_rotation.squaredNorm() == 0.0) reader.FailRecord("zero quaternion");
    image.cam_from_world_translation.x() = reader.ReadFinite("tx");
    image.cam_from_world_translation.y() = reader.ReadFinite("ty");
    image.cam_from_world_translation.z() = reader.ReadFinite("tz");
    image.camera_id = reader.Read<uint32_t>("camera_id");
    if (!cameras.contains(image.camera_id)) {
      reader.FailRecord(StrCat("image ", image.image_id, " references unknown camera id ",
                               image.camera_id));
    }
    image.name = reader.ReadNulTerminated("name");
    if (image.name.empty()) reader.FailRecord("empty image name");
    const uint64_t num_points2D = reader.ReadCount("number of points2D", kPoint2DBytes);
    image.points2D.resize(num_points2D);
    for (ColmapPoint2D& point : image.points2D) {
      point.xy.x() = reader.ReadFinite("points2D x");
      point.xy.y() = reader.ReadFinite("points2D y");
      point.point3D_id = reader.Read<uint64_t>("points2D point3D_id");
    }
    if (!images.emplace(image.image_id, std::move(image)).second) {
      reader.FailRecord("duplicate image id");
    }
  }
  reader.ExpectEnd();
  return images;
}

std::map<uint64_t, ColmapPoint3D> ReadPoints3DBinary(
    const fs::path& file, const std::map<uint32_t, ColmapImage>& images) {
  BinaryReader reader(file);
  std::map<uint64_t, ColmapPoint3D> points3D;
  const uint64_t count = reader.ReadCount("number of points3D", kMinPoint3DBytes);
  for (uint64_t i = 0; i < count; ++i) {
    reader.SetRecord("point3D record", i);
    ColmapPoint3D point;
    point.point3D_id = reader.Read<uint64_t>("point3D_id");
    if (point.point3D_id == kInvalidPoint3DId) reader.FailRecord("reserved invalid point3D id");
    point.xyz.x() = reader.ReadFinite("x");
    point.xyz.y() = reader.ReadFinite("y");
    point.xyz.z() = reader.ReadFinite("z");
    for (uint8_t& channel : point.rgb) channel = reader.Read<uint8_t>("rgb");
    point.error = reader.ReadFinite("error");
    const uint64_t track_length = reader.ReadCount("track length", kTrackElementBytes);
    point.track.resize(track_length);
    for (ColmapTrackElement& element : point.track) {
      element.image_id = reader.Read<uint32_t>("track image_id");
      element.point2D_idx = reader.Read<uint32_t>("track point2D_idx");
    }
    CheckTrack(point, images, [&](std::string_view field, std::string_view what) {
      reader.FailRecord(StrCat(field, ": ", what));
    });
    const uint64_t id = point.point3D_id;
    if (!points3D.emplace(id, std::move(point)).second) {
      reader.FailRecord(StrCat("duplicate point3D id ", id));
    }
  }
  reader.ExpectEnd();
  return points3D;
}

}  // namespace

ColmapModel ReadColmapBinary(const fs::path& dir) {
  return colmap_internal::ReadModelFiles(dir, ".bin", ReadCamerasBinary, ReadImagesBinary, ReadPoints3DBinary);
}

void WriteColmapBinary(const ColmapModel& model, const fs::path& dir) {
  colmap_internal::PrepareModelWrite(model, dir, ".bin");

  BinaryWriter cameras;
  cameras.Write<uint64_t>(model.cameras.size());
  for (const auto& [camera_id, camera] : model.cameras) {
    cameras.Write<uint32_t>(camera_id);
    cameras.Write<int32_t>(static_cast<int32_t>(camera.intrinsics.model));
    cameras.Write<uint64_t>(static_cast<uint64_t>(camera.intrinsics.width));
    cameras.Write<uint64_t>(static_cast<uint64_t>(camera.intrinsics.height));
    for (const double param : camera.intrinsics.params) cameras.Write<double>(param);
  }

  BinaryWriter images;
  images.Write<uint64_t>(model.images.size());
  for (const auto& [image_id, image] : model.images) {
    const Eigen::Quaterniond& q = image.cam_from_world_rotation;
    images.Write<uint32_t>(image_id);
    images.Write<double>(q.w());
    images.Write<double>(q.x());
    images.Write<double>(q.y());
    images.Write<double>(q.z());
    for (int i = 0; i < 3; ++i) images.Write<double>(image.cam_from_world_translation[i]);
    images.Write<uint32_t>(image.camera_id);
    images.WriteNulTerminated(image.name);
    images.Write<uint64_t>(image.points2D.size());
    for (const ColmapPoint2D& point : image.points2D) {
      images.Write<double>(point.xy.x());
      images.Write<double>(point.xy.y());
      images.Write<uint64_t>(point.point3D_id);
    }
  }

  BinaryWriter points;
  points.Write<uint64_t>(model.points3D.size());
  for (const auto& [point3D_id, point] : model.points3D) {
    points.Write<uint64_t>(point3D_id);
    for (int i = 0; i < 3; ++i) points.Write<double>(point.xyz[i]);
    for (const uint8_t channel : point.rgb) points.Write<uint8_t>(channel);
    points.Write<double>(point.error);
    points.Write<uint64_t>(point.track.size());
    for (const ColmapTrackElement& element : point.track) {
      points.Write<uint32_t>(element.image_id);
      points.Write<uint32_t>(element.point2D_idx);
    }
  }

  WriteFileAtomically(dir / "cameras.bin", cameras.data());
  WriteFileAtomically(dir / "images.bin", images.data());
  WriteFileAtomically(dir / "points3D.bin", points.data());
}

}  // namespace ulr
