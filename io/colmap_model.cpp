#include "io/colmap_model.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "io/error.h"

namespace ulr {

Rigid3 ColmapImage::CamFromWorld() const {
  Rigid3 cam_from_world;
  cam_from_world.rotation = cam_from_world_rotation.normalized().toRotationMatrix();
  cam_from_world.translation = cam_from_world_translation;
  return cam_from_world;
}

namespace {

namespace fs = std::filesystem;

std::string ReadWholeFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowIn(path, "file not found");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) ThrowIn(path, StrCat("cannot get the file size: ", ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowIn(path, "cannot open for reading");
  std::string data(static_cast<size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in) ThrowIn(path, "read failed");
  return data;
}

void WriteWholeFile(const fs::path& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) ThrowIn(path, "cannot open for writing");
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) ThrowIn(path, "write failed");
}

void CreateDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) ThrowIn(dir, StrCat("cannot create directory: ", ec.message()));
}

std::string Quoted(std::string_view text) { return StrCat('"', text, '"'); }

bool HasWhitespace(std::string_view text) {
  return text.find_first_of(" \t\n\r\v\f") != std::string_view::npos;
}

double MeanOrZero(size_t sum, size_t count) {
  return count == 0 ? 0.0 : static_cast<double>(sum) / static_cast<double>(count);
}

// Shared by the readers and the writers: a track must point at an existing
// observation, or users of the model would index out of range.
// `fail(field, what)` throws.
template <typename FailFn>
void CheckTrack(const ColmapPoint3D& point, const std::map<uint32_t, ColmapImage>& images,
                FailFn fail) {
  for (size_t i = 0; i < point.track.size(); ++i) {
    const ColmapTrackElement& element = point.track[i];
    const auto image = images.find(element.image_id);
    if (image == images.end()) {
      fail(StrCat("TRACK[", i, "]"), StrCat("point3D ", point.point3D_id,
                                             " references unknown image id ", element.image_id));
    } else if (element.point2D_idx >= image->second.points2D.size()) {
      fail(StrCat("TRACK[", i, "]"),
           StrCat("point3D ", point.point3D_id, ": POINT2D_IDX ", element.point2D_idx,
                  " out of range, image ", element.image_id, " has ",
                  image->second.points2D.size(), " points2D"));
    }
  }
}

////////////////////////////////////////////////////////////////////////////////
// Validation shared by the two writers: refuse what we could not read back.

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

////////////////////////////////////////////////////////////////////////////////
// Text

struct TextLine {
  int number;             // 1-based, for messages
  std::string_view text;  // trimmed of surrounding whitespace (incl. CR of CRLF)
};

std::string_view Trim(std::string_view text) {
  constexpr std::string_view kSpace = " \t\r\n\v\f";
  const size_t begin = text.find_first_not_of(kSpace);
  if (begin == std::string_view::npos) return {};
  const size_t end = text.find_last_not_of(kSpace);
  return text.substr(begin, end - begin + 1);
}

std::vector<TextLine> SplitLines(std::string_view data) {
  std::vector<TextLine> lines;
  int number = 1;
  size_t begin = 0;
  while (begin < data.size()) {
    size_t end = data.find('\n', begin);
    if (end == std::string_view::npos) end = data.size();
    lines.push_back({number++, Trim(data.substr(begin, end - begin))});
    begin = end + 1;
  }
  return lines;
}

bool IsSkippable(const TextLine& line) { return line.text.empty() || line.text[0] == '#'; }

// COLMAP splits on single spaces; runs of spaces or tabs are accepted here too.
std::vector<std::string_view> Tokenize(std::string_view text) {
  std::vector<std::string_view> tokens;
  size_t begin = 0;
  while (true) {
    begin = text.find_first_not_of(" \t", begin);
    if (begin == std::string_view::npos) break;
    size_t end = text.find_first_of(" \t", begin);
    if (end == std::string_view::npos) end = text.size();
    tokens.push_back(text.substr(begin, end - begin));
    begin = end;
  }
  return tokens;
}

// Where a text value came from, for "FILE: line N: FIELD: what".
struct LineContext {
  const fs::path& file;
  int line;

  [[noreturn]] void Fail(std::string_view field, std::string_view what) const {
    ThrowIn(file, StrCat("line ", line, ": ", field), what);
  }
};

template <typename Int>
Int ParseInt(std::string_view token, const LineContext& context, std::string_view field) {
  Int value{};
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::result_out_of_range) {
    context.Fail(field, StrCat("integer ", Quoted(token), " out of range"));
  }
  if (ec != std::errc() || ptr != end) {
    context.Fail(field, StrCat("expected an integer, got ", Quoted(token)));
  }
  return value;
}

double ParseDouble(std::string_view token, const LineContext& context, std::string_view field) {
  // COLMAP reads numbers with std::stold, which accepts a leading '+'; from_chars
  // does not.
  std::string_view digits = token;
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-') digits.remove_prefix(1);
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    context.Fail(field, StrCat("expected a number, got ", Quoted(token)));
  }
  if (!std::isfinite(value)) context.Fail(field, StrCat("must be finite, got ", Quoted(token)));
  return value;
}

void AppendDouble(std::string& out, double value) {
  // 17 significant digits (%.17g, COLMAP's precision(17)), not the shortest
  // round-trip form: COLMAP parses with std::stold and then narrows to double, and
  // a shortest string can lie so close to a rounding midpoint that the two
  // roundings land 1 ulp off (seen with COLMAP 3.8's model_converter). 17 digits
  // stay >= 0.05 ulp from any midpoint, so both readers get the exact double.
  char buffer[32];
  const auto [ptr, ec] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 17);
  out.append(buffer, ptr);
}

template <typename Int>
void AppendInt(std::string& out, Int value) {
  char buffer[24];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, ptr);
}

std::map<uint32_t, ColmapCamera> ReadCamerasText(const fs::path& file) {
  const std::string data = ReadWholeFile(file);
  std::map<uint32_t, ColmapCamera> cameras;
  for (const TextLine& line : SplitLines(data)) {
    if (IsSkippable(line)) continue;
    const LineContext context{file, line.number};
    const std::vector<std::string_view> tokens = Tokenize(line.text);
    if (tokens.size() < 4) {
      context.Fail("camera", StrCat("expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS..., got ",
                                    tokens.size(), " fields"));
    }
    ColmapCamera camera;
    camera.camera_id = ParseInt<uint32_t>(tokens[0], context, "CAMERA_ID");
    const std::optional<CameraModelId> model = CameraModelFromName(tokens[1]);
    if (!model) context.Fail("MODEL", StrCat("unknown camera model ", Quoted(tokens[1])));
    camera.intrinsics.model = *model;
    camera.intrinsics.width = ParseInt<int>(tokens[2], context, "WIDTH");
    camera.intrinsics.height = ParseInt<int>(tokens[3], context, "HEIGHT");
    for (size_t i = 4; i < tokens.size(); ++i) {
      camera.intrinsics.params.push_back(
          ParseDouble(tokens[i], context, StrCat("PARAMS[", i - 4, "]")));
    }
    CheckIntrinsics(camera.intrinsics, file,
                    StrCat("line ", line.number, ": camera ", camera.camera_id));
    if (!cameras.emplace(camera.camera_id, camera).second) {
      context.Fail("CAMERA_ID", StrCat("duplicate camera id ", camera.camera_id));
    }
  }
  return cameras;
}

std::map<uint32_t, ColmapImage> ReadImagesText(const fs::path& file,
                                               const std::map<uint32_t, ColmapCamera>& cameras) {
  const std::string data = ReadWholeFile(file);
  const std::vector<TextLine> lines = SplitLines(data);
  std::map<uint32_t, ColmapImage> images;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (IsSkippable(lines[i])) continue;
    const LineContext context{file, lines[i].number};
    const std::vector<std::string_view> tokens = Tokenize(lines[i].text);
    if (tokens.size() > 10) {
      context.Fail("NAME", "more than 10 fields: image names cannot contain whitespace in the "
                           "COLMAP text format");
    }
    if (tokens.size() < 10) {
      context.Fail("image", StrCat("expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME, got ",
                                   tokens.size(), " fields"));
    }
    ColmapImage image;
    image.image_id = ParseInt<uint32_t>(tokens[0], context, "IMAGE_ID");
    const double qw = ParseDouble(tokens[1], context, "QW");
    const double qx = ParseDouble(tokens[2], context, "QX");
    const double qy = ParseDouble(tokens[3], context, "QY");
    const double qz = ParseDouble(tokens[4], context, "QZ");
    image.cam_from_world_rotation = Eigen::Quaterniond(qw, qx, qy, qz);
    if (image.cam_from_world_rotation.squaredNorm() == 0.0) context.Fail("QW", "zero quaternion");
    image.cam_from_world_translation = {ParseDouble(tokens[5], context, "TX"),
                                        ParseDouble(tokens[6], context, "TY"),
                                        ParseDouble(tokens[7], context, "TZ")};
    image.camera_id = ParseInt<uint32_t>(tokens[8], context, "CAMERA_ID");
    if (!cameras.contains(image.camera_id)) {
      context.Fail("CAMERA_ID", StrCat("image ", image.image_id, " references unknown camera id ",
                                       image.camera_id));
    }
    image.name = std::string(tokens[9]);

    // The second line belongs to this image even when it is empty, so it is taken
    // as is rather than by skipping blank lines (COLMAP reads it the same way).
    if (i + 1 >= lines.size()) {
      context.Fail("POINTS2D", StrCat("image ", image.image_id,
                                      " has no second (POINTS2D) line; file truncated?"));
    }
    ++i;
    const LineContext points_context{file, lines[i].number};
    const std::vector<std::string_view> point_tokens = Tokenize(lines[i].text);
    if (point_tokens.size() % 3 != 0) {
      points_context.Fail("POINTS2D", StrCat("expected (X Y POINT3D_ID) triples, got ",
                                             point_tokens.size(), " fields"));
    }
    image.points2D.resize(point_tokens.size() / 3);
    for (size_t p = 0; p < image.points2D.size(); ++p) {
      ColmapPoint2D& point = image.points2D[p];
      point.xy.x() = ParseDouble(point_tokens[3 * p], points_context, StrCat("POINTS2D[", p, "].X"));
      point.xy.y() =
          ParseDouble(point_tokens[3 * p + 1], points_context, StrCat("POINTS2D[", p, "].Y"));
      const std::string_view id = point_tokens[3 * p + 2];
      point.point3D_id =
          id == "-1" ? kInvalidPoint3DId
                     : ParseInt<uint64_t>(id, points_context, StrCat("POINTS2D[", p, "].POINT3D_ID"));
    }
    if (!images.emplace(image.image_id, std::move(image)).second) {
      context.Fail("IMAGE_ID", StrCat("duplicate image id ", tokens[0]));
    }
  }
  return images;
}

std::map<uint64_t, ColmapPoint3D> ReadPoints3DText(const fs::path& file,
                                                   const std::map<uint32_t, ColmapImage>& images) {
  const std::string data = ReadWholeFile(file);
  std::map<uint64_t, ColmapPoint3D> points3D;
  for (const TextLine& line : SplitLines(data)) {
    if (IsSkippable(line)) continue;
    const LineContext context{file, line.number};
    const std::vector<std::string_view> tokens = Tokenize(line.text);
    if (tokens.size() < 8 || (tokens.size() - 8) % 2 != 0) {
      context.Fail("point3D",
                   StrCat("expected POINT3D_ID X Y Z R G B ERROR (IMAGE_ID POINT2D_IDX)..., got ",
                          tokens.size(), " fields"));
    }
    ColmapPoint3D point;
    point.point3D_id = ParseInt<uint64_t>(tokens[0], context, "POINT3D_ID");
    if (point.point3D_id == kInvalidPoint3DId) context.Fail("POINT3D_ID", "reserved invalid id");
    point.xyz = {ParseDouble(tokens[1], context, "X"), ParseDouble(tokens[2], context, "Y"),
                 ParseDouble(tokens[3], context, "Z")};
    point.rgb = {ParseInt<uint8_t>(tokens[4], context, "R"),
                 ParseInt<uint8_t>(tokens[5], context, "G"),
                 ParseInt<uint8_t>(tokens[6], context, "B")};
    point.error = ParseDouble(tokens[7], context, "ERROR");
    point.track.resize((tokens.size() - 8) / 2);
    for (size_t t = 0; t < point.track.size(); ++t) {
      point.track[t].image_id =
          ParseInt<uint32_t>(tokens[8 + 2 * t], context, StrCat("TRACK[", t, "].IMAGE_ID"));
      point.track[t].point2D_idx =
          ParseInt<uint32_t>(tokens[9 + 2 * t], context, StrCat("TRACK[", t, "].POINT2D_IDX"));
    }
    CheckTrack(point, images, [&](std::string_view field, std::string_view what) {
      context.Fail(field, what);
    });
    if (!points3D.emplace(point.point3D_id, std::move(point)).second) {
      context.Fail("POINT3D_ID", StrCat("duplicate point3D id ", tokens[0]));
    }
  }
  return points3D;
}

////////////////////////////////////////////////////////////////////////////////
// Binary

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

////////////////////////////////////////////////////////////////////////////////
// Public API

ColmapModel ReadColmapText(const fs::path& dir) {
  ColmapModel model;
  model.cameras = ReadCamerasText(dir / "cameras.txt");
  model.images = ReadImagesText(dir / "images.txt", model.cameras);
  // Optional: see the header.
  const fs::path points_file = dir / "points3D.txt";
  std::error_code ec;
  if (fs::exists(points_file, ec)) model.points3D = ReadPoints3DText(points_file, model.images);
  return model;
}

ColmapModel ReadColmapBinary(const fs::path& dir) {
  ColmapModel model;
  model.cameras = ReadCamerasBinary(dir / "cameras.bin");
  model.images = ReadImagesBinary(dir / "images.bin", model.cameras);
  // Optional: see the header.
  const fs::path points_file = dir / "points3D.bin";
  std::error_code ec;
  if (fs::exists(points_file, ec)) model.points3D = ReadPoints3DBinary(points_file, model.images);
  return model;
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

void WriteColmapText(const ColmapModel& model, const fs::path& dir) {
  ValidateForWrite(model, dir, ".txt");
  CreateDirectory(dir);

  std::string cameras =
      "# Camera list with one line of data per camera:\n"
      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
  cameras += StrCat("# Number of cameras: ", model.cameras.size(), "\n");
  for (const auto& [camera_id, camera] : model.cameras) {
    AppendInt(cameras, camera_id);
    cameras += ' ';
    cameras += CameraModelName(camera.intrinsics.model);
    cameras += ' ';
    AppendInt(cameras, camera.intrinsics.width);
    cameras += ' ';
    AppendInt(cameras, camera.intrinsics.height);
    for (const double param : camera.intrinsics.params) {
      cameras += ' ';
      AppendDouble(cameras, param);
    }
    cameras += '\n';
  }

  size_t num_observations = 0;
  for (const auto& [image_id, image] : model.images) {
    num_observations += static_cast<size_t>(
        std::count_if(image.points2D.begin(), image.points2D.end(),
                      [](const ColmapPoint2D& p) { return p.point3D_id != kInvalidPoint3DId; }));
  }
  std::string images =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
  images += StrCat("# Number of images: ", model.images.size(), ", mean observations per image: ",
                   MeanOrZero(num_observations, model.images.size()), "\n");
  for (const auto& [image_id, image] : model.images) {
    const Eigen::Quaterniond& q = image.cam_from_world_rotation;
    AppendInt(images, image_id);
    for (const double value : {q.w(), q.x(), q.y(), q.z(), image.cam_from_world_translation.x(),
                               image.cam_from_world_translation.y(),
                               image.cam_from_world_translation.z()}) {
      images += ' ';
      AppendDouble(images, value);
    }
    images += ' ';
    AppendInt(images, image.camera_id);
    images += ' ';
    images += image.name;
    images += '\n';
    // Always present, empty or not: readers pair the lines up by position.
    for (size_t p = 0; p < image.points2D.size(); ++p) {
      const ColmapPoint2D& point = image.points2D[p];
      if (p > 0) images += ' ';
      AppendDouble(images, point.xy.x());
      images += ' ';
      AppendDouble(images, point.xy.y());
      images += ' ';
      if (point.point3D_id == kInvalidPoint3DId) {
        images += "-1";
      } else {
        AppendInt(images, point.point3D_id);
      }
    }
    images += '\n';
  }

  size_t track_sum = 0;
  for (const auto& [point3D_id, point] : model.points3D) track_sum += point.track.size();
  std::string points =
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n";
  points += StrCat("# Number of points: ", model.points3D.size(), ", mean track length: ",
                   MeanOrZero(track_sum, model.points3D.size()), "\n");
  for (const auto& [point3D_id, point] : model.points3D) {
    AppendInt(points, point3D_id);
    for (int i = 0; i < 3; ++i) {
      points += ' ';
      AppendDouble(points, point.xyz[i]);
    }
    for (const uint8_t channel : point.rgb) {
      points += ' ';
      AppendInt(points, static_cast<int>(channel));
    }
    points += ' ';
    AppendDouble(points, point.error);
    for (const ColmapTrackElement& element : point.track) {
      points += ' ';
      AppendInt(points, element.image_id);
      points += ' ';
      AppendInt(points, element.point2D_idx);
    }
    points += '\n';
  }

  WriteWholeFile(dir / "cameras.txt", cameras);
  WriteWholeFile(dir / "images.txt", images);
  WriteWholeFile(dir / "points3D.txt", points);
}

void WriteColmapBinary(const ColmapModel& model, const fs::path& dir) {
  ValidateForWrite(model, dir, ".bin");
  CreateDirectory(dir);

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

  WriteWholeFile(dir / "cameras.bin", cameras.data());
  WriteWholeFile(dir / "images.bin", images.data());
  WriteWholeFile(dir / "points3D.bin", points.data());
}

}  // namespace ulr
