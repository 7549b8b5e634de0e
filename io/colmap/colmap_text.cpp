// COLMAP's text model format (cameras.txt, images.txt, points3D.txt).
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

double MeanOrZero(size_t sum, size_t count) {
  return count == 0 ? 0.0 : static_cast<double>(sum) / static_cast<double>(count);
}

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

}  // namespace

ColmapModel ReadColmapText(const fs::path& dir) {
  return colmap_internal::ReadModelFiles(dir, ".txt", ReadCamerasText, ReadImagesText, ReadPoints3DText);
}

void WriteColmapText(const ColmapModel& model, const fs::path& dir) {
  colmap_internal::PrepareModelWrite(model, dir, ".txt");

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

  WriteFileAtomically(dir / "cameras.txt", cameras);
  WriteFileAtomically(dir / "images.txt", images);
  WriteFileAtomically(dir / "points3D.txt", points);
}

}  // namespace ulr
