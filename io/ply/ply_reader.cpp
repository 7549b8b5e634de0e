#include "io/ply/ply.h"


#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/core/error.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

// Limits that keep a hostile header from costing unbounded memory or time. Real
// headers are a few hundred bytes; the values leave room for long comment blocks.
constexpr size_t kMaxHeaderLineLength = 64 * 1024;
constexpr size_t kMaxHeaderBytes = 8 * 1024 * 1024;
constexpr size_t kMaxAsciiTokenLength = 128;

// ---------------------------------------------------------------------------------
// Scalar types.

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct NamedScalarType {
  std::string_view name;
  ScalarType type;
};

// The PLY 1.0 names followed by the sized aliases later writers (VTK, Open3D) use.
constexpr NamedScalarType kScalarTypes[] = {
    {"char", ScalarType::kInt8},       {"uchar", ScalarType::kUint8},
    {"short", ScalarType::kInt16},     {"ushort", ScalarType::kUint16},
    {"int", ScalarType::kInt32},       {"uint", ScalarType::kUint32},
    {"float", ScalarType::kFloat32},   {"double", ScalarType::kFloat64},
    {"int8", ScalarType::kInt8},       {"uint8", ScalarType::kUint8},
    {"int16", ScalarType::kInt16},     {"uint16", ScalarType::kUint16},
    {"int32", ScalarType::kInt32},     {"uint32", ScalarType::kUint32},
    {"float32", ScalarType::kFloat32}, {"float64", ScalarType::kFloat64},
};

std::optional<ScalarType> ParseScalarType(std::string_view name) {
  for (const NamedScalarType& entry : kScalarTypes) {
    if (entry.name == name) return entry.type;
  }
  return std::nullopt;
}

std::string_view ScalarTypeName(ScalarType type) {
  for (const NamedScalarType& entry : kScalarTypes) {
    if (entry.type == type) return entry.name;
  }
  return "?";
}

size_t ScalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kFloat64:
      return 8;
  }
  return 8;
}

bool IsIntegral(ScalarType type) {
  return type != ScalarType::kFloat32 && type != ScalarType::kFloat64;
}

// Value range of an integral type, for validating ASCII values.
std::pair<int64_t, int64_t> IntegralRange(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
      return {std::numeric_limits<int8_t>::min(), std::numeric_limits<int8_t>::max()};
    case ScalarType::kUint8:
      return {0, std::numeric_limits<uint8_t>::max()};
    case ScalarType::kInt16:
      return {std::numeric_limits<int16_t>::min(), std::numeric_limits<int16_t>::max()};
    case ScalarType::kUint16:
      return {0, std::numeric_limits<uint16_t>::max()};
    case ScalarType::kInt32:
      return {std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()};
    default:
      return {0, std::numeric_limits<uint32_t>::max()};
  }
}

template <typename T>
double LoadScalar(const char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<double>(value);
}

// ---------------------------------------------------------------------------------
// Header.

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // for a list: the type of its entries
  std::optional<ScalarType> count_type;    // set exactly for list properties

  bool IsList() const { return count_type.has_value(); }
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;

  const PlyProperty* Find(std::string_view property_name) const {
    for (const PlyProperty& property : properties) {
      if (property.name == property_name) return &property;
    }
    return nullptr;
  }
};

enum class Encoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  Encoding encoding = Encoding::kAscii;
  std::vector<PlyElement> elements;
};

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t begin = 0;
  while (true) {
    begin = line.find_first_not_of(" \t", begin);
    if (begin == std::string_view::npos) break;
    const size_t end = std::min(line.find_first_of(" \t", begin), line.size());
    words.push_back(line.substr(begin, end - begin));
    begin = end;
  }
  return words;
}

// A token quoted in an error message: a binary file mislabelled ascii would otherwise
// put raw bytes into the terminal.
std::string Printable(std::string_view text) {
  std::string printable(text);
  for (char& c : printable) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return printable;
}

bool IsAsciiSpace(int c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// ---------------------------------------------------------------------------------
// Input.

// Buffered sequential reader that knows how many bytes are left, so that counts in the
// header can be checked against the file before they size any allocation. It reads no
// further than the size the file had when opened.
class ByteReader {
 public:
  explicit ByteReader(const fs::path& path) {
    std::error_code error;
    const fs::file_status status = fs::status(path, error);
    if (status.type() == fs::file_type::not_found) {
      ThrowIn(path, "cannot open: file does not exist");
    }
    if (error) ThrowIn(path, StrCat("cannot open: ", error.message()));  // e.g. permission
    if (!fs::is_regular_file(status)) ThrowIn(path, "cannot open: not a regular file");
    size_ = fs::file_size(path, error);
    if (error) ThrowIn(path, StrCat("cannot open: ", error.message()));
    file_.open(path, std::ios::binary);
    if (!file_) ThrowIn(path, "cannot open for reading");
    in_ = &file_;
    buffer_.resize(static_cast<size_t>(std::clamp<uint64_t>(size_, 1, 1 << 20)));
  }

  // A PLY held in memory (a member of an archive).
  explicit ByteReader(std::string bytes) : size_(bytes.size()), memory_(std::move(bytes)) {
    in_ = &memory_;
    buffer_.resize(static_cast<size_t>(std::clamp<uint64_t>(size_, 1, 1 << 20)));
  }

  uint64_t Remaining() const { return size_ - consumed_; }

  // The next byte, or -1 at the end of the file.
  int Get() {
    if (Remaining() == 0 || (pos_ == end_ && !Fill())) return -1;
    ++consumed_;
    return static_cast<unsigned char>(buffer_[pos_++]);
  }

  // Copies the next `n` bytes to `out`; false (with unspecified progress) if the file
  // ends first.
  bool Read(char* out, size_t n) {
    if (n > Remaining()) return false;
    while (n > 0) {
      if (pos_ == end_ && !Fill()) return false;
      const size_t chunk = std::min(n, end_ - pos_);
      std::memcpy(out, buffer_.data() + pos_, chunk);
      out += chunk;
      n -= chunk;
      pos_ += chunk;
      consumed_ += chunk;
    }
    return true;
  }

  bool Skip(uint64_t n) {
    if (n > Remaining()) return false;
    while (n > 0) {
      if (pos_ == end_ && !Fill()) return false;
      const size_t chunk = static_cast<size_t>(std::min<uint64_t>(n, end_ - pos_));
      n -= chunk;
      pos_ += chunk;
      consumed_ += chunk;
    }
    return true;
  }

 private:
  bool Fill() {
    in_->read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    pos_ = 0;
    end_ = static_cast<size_t>(in_->gcount());
    return end_ > 0;
  }

  uint64_t size_ = 0;
  std::ifstream file_;
  std::istringstream memory_;
  std::istream* in_ = nullptr;
  std::vector<char> buffer_;
  size_t pos_ = 0;
  size_t end_ = 0;
  uint64_t consumed_ = 0;
};

class PlyParser {
 public:
  PlyParser(const fs::path& path, const PlyReadOptions& options) : path_(path), reader_(path), options_(options) {}
  // `source` names the bytes in errors ("model.zip:mesh.ply").
  PlyParser(std::string bytes, const std::string& source, const PlyReadOptions& options)
      : path_(source), reader_(std::move(bytes)), options_(options) {}

  TriangleMesh Parse() {
    const PlyHeader header = ReadHeader();
    encoding_ = header.encoding;
    const bool file_big_endian = encoding_ == Encoding::kBinaryBigEndian;
    swap_bytes_ = encoding_ != Encoding::kAscii &&
                  file_big_endian != (std::endian::native == std::endian::big);

    const PlyElement* vertex_element = nullptr;
    for (const PlyElement& element : header.elements) {
      if (element.name == "vertex") vertex_element = &element;
    }
    if (vertex_element == nullptr) ThrowIn(path_, "no vertex element");

    for (const PlyElement& element : header.elements) {
      element_ = &element;
      item_ = 0;
      if (&element == vertex_element) {
        ReadVertices(element);
      } else if (element.name == "face") {
        // Indices are checked against the declared vertex count, which the header
        // fixes even when faces come first in the file.
        ReadFaces(element, vertex_element->count);
      } else {
        SkipElement(element);
      }
    }
    // Trailing bytes after the last element are ignored: some writers pad files.
    if (!non_finite_.empty()) DropNonFiniteVertices();
    return std::move(mesh_);
  }

  size_t dropped() const { return non_finite_.size(); }

 private:
  enum class LineStatus { kOk, kEndOfFile, kTooLong };

  // A header line without its '\n' (and without a '\r' before it, for CRLF files).
  LineStatus ReadLine(std::string* line, size_t max_length) {
    line->clear();
    int c = reader_.Get();
    if (c < 0) return LineStatus::kEndOfFile;
    while (c >= 0 && c != '\n') {
      if (line->size() == max_length) return LineStatus::kTooLong;
      line->push_back(static_cast<char>(c));
      c = reader_.Get();
    }
    if (!line->empty() && line->back() == '\r') line->pop_back();
    return LineStatus::kOk;
  }

  PlyHeader ReadHeader() {
    std::string line;
    // The magic line decides "is this PLY at all" before any other message could
    // confuse, e.g., a JPEG passed by mistake.
    if (ReadLine(&line, 8) != LineStatus::kOk || line != "ply") {
      ThrowIn(path_, "not a PLY file (first line is not 'ply')");
    }

    PlyHeader header;
    bool have_format = false;
    size_t header_bytes = 4;
    for (size_t line_number = 2;; ++line_number) {
      const std::string where = StrCat("header line ", line_number);
      const LineStatus status = ReadLine(&line, kMaxHeaderLineLength);
      if (status == LineStatus::kEndOfFile) ThrowIn(path_, "header has no end_header line");
      if (status == LineStatus::kTooLong) ThrowIn(path_, where, "line too long");
      header_bytes += line.size() + 1;
      if (header_bytes > kMaxHeaderBytes) ThrowIn(path_, "header too large");

      const std::vector<std::string_view> words = SplitWords(line);
      if (words.empty()) continue;
      const std::string_view keyword = words[0];
      if (keyword == "comment" || keyword == "obj_info") continue;

      if (keyword == "end_header") {
        if (words.size() != 1) ThrowIn(path_, where, StrCat("malformed line '", line, "'"));
        break;
      }
      if (keyword == "format") {
        if (have_format) ThrowIn(path_, where, "second format line");
        if (words.size() != 3) ThrowIn(path_, where, StrCat("malformed format line '", line, "'"));
        if (words[1] == "ascii") {
          header.encoding = Encoding::kAscii;
        } else if (words[1] == "binary_little_endian") {
          header.encoding = Encoding::kBinaryLittleEndian;
        } else if (words[1] == "binary_big_endian") {
          header.encoding = Encoding::kBinaryBigEndian;
        } else {
          ThrowIn(path_, where, StrCat("unsupported format '", words[1], "'"));
        }
        if (words[2] != "1.0" && words[2] != "1") {
          ThrowIn(path_, where, StrCat("unsupported PLY version '", words[2], "'"));
        }
        have_format = true;
      } else if (keyword == "element") {
        if (!have_format) ThrowIn(path_, where, "element before the format line");
        if (words.size() != 3) {
          ThrowIn(path_, where, StrCat("malformed element line '", line, "'"));
        }
        PlyElement element;
        element.name = std::string(words[1]);
        const auto [end, error] =
            std::from_chars(words[2].data(), words[2].data() + words[2].size(), element.count);
        if (error != std::errc() || end != words[2].data() + words[2].size()) {
          ThrowIn(path_, where,
                  StrCat("invalid count '", words[2], "' of element '", element.name, "'"));
        }
        for (const PlyElement& other : header.elements) {
          if (other.name == element.name) {
            ThrowIn(path_, where, StrCat("second element '", element.name, "'"));
          }
        }
        header.elements.push_back(std::move(element));
      } else if (keyword == "property") {
        if (header.elements.empty()) ThrowIn(path_, where, "property before any element");
        PlyElement& element = header.elements.back();
        PlyProperty property;
        const bool is_list = words.size() >= 2 && words[1] == "list";
        if (words.size() != (is_list ? 5u : 3u)) {
          ThrowIn(path_, where, StrCat("malformed property line '", line, "'"));
        }
        const std::string_view type_name = is_list ? words[3] : words[1];
        const std::optional<ScalarType> type = ParseScalarType(type_name);
        if (!type) ThrowIn(path_, where, StrCat("unknown property type '", type_name, "'"));
        property.type = *type;
        if (is_list) {
          property.count_type = ParseScalarType(words[2]);
          if (!property.count_type) {
            ThrowIn(path_, where, StrCat("unknown list count type '", words[2], "'"));
          }
          if (!IsIntegral(*property.count_type)) {
            ThrowIn(path_, where,
                    StrCat("list count type must be an integer type (got '", words[2], "')"));
          }
        }
        property.name = std::string(words.back());
        if (element.Find(property.name) != nullptr) {
          ThrowIn(path_, where,
                  StrCat("second property '", property.name, "' in element '", element.name, "'"));
        }
        element.properties.push_back(std::move(property));
      } else {
        ThrowIn(path_, where, StrCat("unknown header keyword '", keyword, "'"));
      }
    }
    if (!have_format) ThrowIn(path_, "header has no format line");
    return header;
  }

  // --- Error context: which element and item the reader is in. ---

  std::string Where() const { return StrCat("element '", element_->name, "' at item ", item_); }

  [[noreturn]] void Truncated() const { ThrowIn(path_, StrCat("file truncated in ", Where())); }

  // --- Values. ---

  double ReadValue(ScalarType type) {
    return encoding_ == Encoding::kAscii ? ReadAsciiValue(type) : ReadBinaryValue(type);
  }

  double ReadBinaryValue(ScalarType type) {
    char bytes[8];
    const size_t size = ScalarSize(type);
    if (!reader_.Read(bytes, size)) Truncated();
    if (swap_bytes_) std::reverse(bytes, bytes + size);
    // Every PLY type is at most 32-bit integral or a double, so a double holds each
    // value exactly.
    switch (type) {
      case ScalarType::kInt8:
        return LoadScalar<int8_t>(bytes);
      case ScalarType::kUint8:
        return LoadScalar<uint8_t>(bytes);
      case ScalarType::kInt16:
        return LoadScalar<int16_t>(bytes);
      case ScalarType::kUint16:
        return LoadScalar<uint16_t>(bytes);
      case ScalarType::kInt32:
        return LoadScalar<int32_t>(bytes);
      case ScalarType::kUint32:
        return LoadScalar<uint32_t>(bytes);
      case ScalarType::kFloat32:
        return LoadScalar<float>(bytes);
      case ScalarType::kFloat64:
        return LoadScalar<double>(bytes);
    }
    return 0.0;
  }

  // ASCII values are whitespace-separated tokens; line breaks carry no meaning, which
  // also tolerates writers that wrap long lists.
  double ReadAsciiValue(ScalarType type) {
    token_.clear();
    int c = reader_.Get();
    while (c >= 0 && IsAsciiSpace(c)) c = reader_.Get();
    if (c < 0) Truncated();
    while (c >= 0 && !IsAsciiSpace(c)) {
      if (token_.size() == kMaxAsciiTokenLength) {
        ThrowIn(path_, StrCat("invalid ", ScalarTypeName(type), " value '", Printable(token_),
                              "...' in ", Where()));
      }
      token_.push_back(static_cast<char>(c));
      c = reader_.Get();
    }

    std::string_view text = token_;
    if (text.size() > 1 && text.front() == '+') text.remove_prefix(1);  // from_chars: no '+'
    const char* const first = text.data();
    const char* const last = first + text.size();
    if (IsIntegral(type)) {
      int64_t value = 0;
      const auto [end, error] = std::from_chars(first, last, value);
      if (error != std::errc() || end != last) BadAsciiValue(type);
      const auto [min, max] = IntegralRange(type);
      if (value < min || value > max) {
        ThrowIn(path_, StrCat("value ", token_, " out of range for ", ScalarTypeName(type), " in ",
                              Where()));
      }
      return static_cast<double>(value);
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (end != last) BadAsciiValue(type);
    if (error == std::errc::result_out_of_range) {
      // from_chars leaves `value` alone on over/underflow; strtod gives the limit the
      // binary formats would hold (+-inf or a tiny value), judged like those.
      value = std::strtod(token_.c_str(), nullptr);
    } else if (error != std::errc()) {
      BadAsciiValue(type);
    }
    if (type == ScalarType::kFloat32) {
      // Narrow like a binary float would hold it; out of float range is inf (an
      // explicit case: the plain conversion would be undefined).
      constexpr double kFloatMax = std::numeric_limits<float>::max();
      if (std::abs(value) > kFloatMax) return value * std::numeric_limits<double>::infinity();
      return static_cast<double>(static_cast<float>(value));
    }
    return value;
  }

  [[noreturn]] void BadAsciiValue(ScalarType type) const {
    ThrowIn(path_, StrCat("invalid ", ScalarTypeName(type), " value '", Printable(token_), "' in ",
                          Where()));
  }

  // --- Lists and elements. ---

  // The entry count of a list, checked against the bytes left so that it cannot size
  // an allocation or a loop beyond what the file holds.
  uint64_t ReadListCount(const PlyProperty& property) {
    const double count = ReadValue(*property.count_type);
    if (count < 0.0) {
      ThrowIn(path_, StrCat("negative list count ", count, " for property '", property.name,
                            "' in ", Where()));
    }
    const uint64_t entry_bytes = encoding_ == Encoding::kAscii ? 1 : ScalarSize(property.type);
    const uint64_t remaining = reader_.Remaining();
    if (count > static_cast<double>(remaining / entry_bytes)) {
      // A wild count and a file cut inside the list look the same from here.
      ThrowIn(path_, StrCat("list count ", count, " too large for property '", property.name,
                            "' in ", Where(), ": needs at least ", count, " x ", entry_bytes,
                            " bytes but only ", remaining, " remain (corrupt or truncated file)"));
    }
    return static_cast<uint64_t>(count);
  }

  void SkipProperty(const PlyProperty& property) {
    if (!property.IsList()) {
      SkipValues(property.type, 1);
      return;
    }
    SkipValues(property.type, ReadListCount(property));
  }

  void SkipValues(ScalarType type, uint64_t count) {
    if (encoding_ != Encoding::kAscii) {
      // count * size cannot overflow: ReadListCount bounded count by the file size.
      if (!reader_.Skip(count * ScalarSize(type))) Truncated();
      return;
    }
    for (uint64_t i = 0; i < count; ++i) ReadAsciiValue(type);
  }

  // A lower bound on the bytes one item of `element` takes in the file. `polygon`, if
  // given, is a list known to need at least 3 entries.
  uint64_t MinItemBytes(const PlyElement& element, const PlyProperty* polygon) const {
    uint64_t bytes = 0;
    for (const PlyProperty& property : element.properties) {
      const uint64_t entries = &property == polygon ? 3 : 0;
      if (encoding_ == Encoding::kAscii) {
        bytes += 1 + entries;  // every value is at least one character
      } else if (property.IsList()) {
        bytes += ScalarSize(*property.count_type) + entries * ScalarSize(property.type);
      } else {
        bytes += ScalarSize(property.type);
      }
    }
    return bytes;
  }

  // A header may claim any count; refuse one the rest of the file cannot hold before
  // it sizes an allocation.
  void CheckCountFitsFile(const PlyElement& element, uint64_t min_item_bytes) const {
    const uint64_t remaining = reader_.Remaining();
    if (min_item_bytes > 0 && element.count > remaining / min_item_bytes) {
      ThrowIn(path_, StrCat("file truncated in element '", element.name, "': header declares ",
                            element.count, " items of at least ", min_item_bytes,
                            " bytes but only ", remaining, " bytes remain"));
    }
  }

  void SkipElement(const PlyElement& element) {
    // Without properties an item has no bytes, whatever the count says.
    if (element.properties.empty()) return;
    CheckCountFitsFile(element, MinItemBytes(element, nullptr));
    const bool fixed_size =
        encoding_ != Encoding::kAscii &&
        std::none_of(element.properties.begin(), element.properties.end(),
                     [](const PlyProperty& property) { return property.IsList(); });
    if (fixed_size) {
      // Cannot overflow: CheckCountFitsFile bounded count * item size by the file size.
      if (!reader_.Skip(element.count * MinItemBytes(element, nullptr))) Truncated();
      return;
    }
    for (item_ = 0; item_ < element.count; ++item_) {
      for (const PlyProperty& property : element.properties) SkipProperty(property);
    }
  }

  // Index of the scalar property `name` of the vertex element, if present.
  std::optional<size_t> FindScalar(const PlyElement& element, std::string_view name) const {
    const PlyProperty* property = element.Find(name);
    if (property == nullptr) return std::nullopt;
    if (property->IsList()) {
      ThrowIn(path_, StrCat("vertex property '", name, "' is a list, expected a scalar"));
    }
    return static_cast<size_t>(property - element.properties.data());
  }

  // Indices of a property triple such as nx/ny/nz: all three or none.
  std::optional<std::array<size_t, 3>> FindTriple(const PlyElement& element,
                                                  const std::array<std::string_view, 3>& names,
                                                  std::string_view what) const {
    const std::optional<size_t> a = FindScalar(element, names[0]);
    const std::optional<size_t> b = FindScalar(element, names[1]);
    const std::optional<size_t> c = FindScalar(element, names[2]);
    if (a && b && c) return std::array<size_t, 3>{*a, *b, *c};
    if (a || b || c) ThrowIn(path_, StrCat("vertex element has only some of ", what));
    return std::nullopt;
  }

  static uint8_t ColorChannel(double value, ScalarType type) {
    // Float colours are 0..1 by convention, integer colours 0..255; clamping keeps a
    // ushort or out-of-range value from wrapping around.
    if (!IsIntegral(type)) value *= 255.0;
    if (!(value > 0.0)) return 0;  // also NaN
    if (value >= 255.0) return 255;
    return static_cast<uint8_t>(std::lround(value));
  }

  void ReadVertices(const PlyElement& element) {
    std::array<size_t, 3> position;
    for (size_t k = 0; k < 3; ++k) {
      const std::string_view name = std::array<std::string_view, 3>{"x", "y", "z"}[k];
      const std::optional<size_t> index = FindScalar(element, name);
      if (!index) ThrowIn(path_, StrCat("vertex element has no x/y/z (missing '", name, "')"));
      position[k] = *index;
    }
    const std::optional<std::array<size_t, 3>> normal =
        FindTriple(element, {"nx", "ny", "nz"}, "nx/ny/nz");
    const std::optional<std::array<size_t, 3>> color =
        FindTriple(element, {"red", "green", "blue"}, "red/green/blue");

    CheckCountFitsFile(element, MinItemBytes(element, nullptr));
    const size_t count = static_cast<size_t>(element.count);
    mesh_.vertices.reserve(count);
    if (normal) mesh_.normals.reserve(count);
    if (color) mesh_.colors.reserve(count);

    std::vector<double> values(element.properties.size(), 0.0);
    for (item_ = 0; item_ < element.count; ++item_) {
      for (size_t i = 0; i < element.properties.size(); ++i) {
        const PlyProperty& property = element.properties[i];
        if (property.IsList()) {
          SkipProperty(property);
        } else {
          values[i] = ReadValue(property.type);
        }
      }
      const Eigen::Vector3d vertex(values[position[0]], values[position[1]], values[position[2]]);
      bool finite = vertex.allFinite();
      if (!finite && !options_.drop_non_finite) {
        ThrowIn(path_, StrCat("non-finite vertex coordinate at vertex ", item_));
      }
      mesh_.vertices.push_back(vertex);
      if (normal) {
        const Eigen::Vector3d n(values[(*normal)[0]], values[(*normal)[1]], values[(*normal)[2]]);
        if (!n.allFinite() && !options_.drop_non_finite) ThrowIn(path_, StrCat("non-finite normal at vertex ", item_));
        finite = finite && n.allFinite();
        mesh_.normals.push_back(n);
      }
      if (!finite) non_finite_.push_back(static_cast<uint32_t>(item_));
      if (color) {
        std::array<uint8_t, 3> rgb;
        for (size_t k = 0; k < 3; ++k) {
          const size_t index = (*color)[k];
          rgb[k] = ColorChannel(values[index], element.properties[index].type);
        }
        mesh_.colors.push_back(rgb);
      }
    }
  }

  void ReadFaces(const PlyElement& element, uint64_t num_vertices) {
    const PlyProperty* polygon = element.Find("vertex_indices");
    if (polygon == nullptr) polygon = element.Find("vertex_index");
    if (polygon == nullptr) {
      ThrowIn(path_, "face element has no vertex_indices (or vertex_index) property");
    }
    if (!polygon->IsList()) {
      ThrowIn(path_, StrCat("face property '", polygon->name, "' is not a list"));
    }
    if (!IsIntegral(polygon->type)) {
      ThrowIn(path_,
              StrCat("face property '", polygon->name, "' must have an integer index type (got ",
                     ScalarTypeName(polygon->type), ")"));
    }

    CheckCountFitsFile(element, MinItemBytes(element, polygon));
    mesh_.faces.reserve(static_cast<size_t>(element.count));
    std::vector<uint32_t> indices;
    for (item_ = 0; item_ < element.count; ++item_) {
      for (const PlyProperty& property : element.properties) {
        if (&property != polygon) {
          SkipProperty(property);
          continue;
        }
        const uint64_t count = ReadListCount(property);
        if (count < 3) {
          ThrowIn(path_, StrCat("face ", item_, " has ", count, " vertices (need at least 3)"));
        }
        indices.clear();
        for (uint64_t k = 0; k < count; ++k) {
          const double index = ReadValue(property.type);
          if (index < 0.0 || index >= static_cast<double>(num_vertices)) {
            ThrowIn(path_, StrCat("face ", item_, ": vertex index ", index, " out of range (",
                                  num_vertices, " vertices)"));
          }
          indices.push_back(static_cast<uint32_t>(index));
        }
        // A fan keeps the polygon's winding; it is exact for the convex polygons that
        // writers emit in practice.
        for (size_t k = 1; k + 1 < indices.size(); ++k) {
          mesh_.faces.push_back({indices[0], indices[k], indices[k + 1]});
        }
      }
    }
  }

  // The vertices of non_finite_ and every face that uses one, removed; the others
  // renumbered in order.
  void DropNonFiniteVertices() {
    std::vector<bool> bad(mesh_.vertices.size(), false);
    for (const uint32_t v : non_finite_) bad[v] = true;
    std::vector<uint32_t> index(mesh_.vertices.size(), 0);
    TriangleMesh kept;
    for (size_t v = 0; v < mesh_.vertices.size(); ++v) {
      if (bad[v]) continue;
      index[v] = static_cast<uint32_t>(kept.vertices.size());
      kept.vertices.push_back(mesh_.vertices[v]);
      if (!mesh_.normals.empty()) kept.normals.push_back(mesh_.normals[v]);
      if (!mesh_.colors.empty()) kept.colors.push_back(mesh_.colors[v]);
    }
    for (const auto& f : mesh_.faces) {
      if (bad[f[0]] || bad[f[1]] || bad[f[2]]) continue;
      kept.faces.push_back({index[f[0]], index[f[1]], index[f[2]]});
    }
    mesh_ = std::move(kept);
  }

  fs::path path_;
  ByteReader reader_;
  PlyReadOptions options_;
  std::vector<uint32_t> non_finite_;  // vertices left out under options_.drop_non_finite
  Encoding encoding_ = Encoding::kAscii;
  bool swap_bytes_ = false;
  const PlyElement* element_ = nullptr;
  uint64_t item_ = 0;
  std::string token_;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh ReadPly(const std::filesystem::path& path, const PlyReadOptions& options, size_t* dropped) {
  PlyParser parser(path, options);
  TriangleMesh mesh = parser.Parse();
  if (dropped != nullptr) *dropped = parser.dropped();
  return mesh;
}

TriangleMesh ReadPlyBytes(std::string bytes, const std::string& source, const PlyReadOptions& options) {
  PlyParser parser(std::move(bytes), source, options);
  return parser.Parse();
}

}  // namespace ulr
