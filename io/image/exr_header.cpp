#include "io/image/exr_header.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {
namespace {

// The OpenEXR file layout: magic, version word (flags in bits 8..), then for each part
// a list of attributes (name\0 type\0 int32 size, value), ended by an empty name; a
// multi-part file ends its list of headers with one more empty name.
constexpr std::array<unsigned char, 4> kMagic = {0x76, 0x2f, 0x31, 0x01};
constexpr uint32_t kLongNamesFlag = 0x400;
constexpr uint32_t kMultipartFlag = 0x1000;

class HeaderReader {
 public:
  explicit HeaderReader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) ThrowIn(path, "cannot open OpenEXR file");
    in_.seekg(0, std::ios::end);
    length_ = static_cast<int64_t>(in_.tellg());
    in_.seekg(0);
  }

  int64_t Remaining() { return length_ - static_cast<int64_t>(in_.tellg()); }

  void ReadBytes(void* out, size_t n, const char* what) {
    if (!in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n))) {
      ThrowIn(path_, StrCat("OpenEXR header ends inside ", what));
    }
  }
  int32_t ReadInt32(const char* what) {
    unsigned char b[4];
    ReadBytes(b, 4, what);  // little-endian, as the format stores it
    return static_cast<int32_t>(uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24);
  }
  // A NUL-terminated name of at most `longest` characters.
  std::string ReadName(size_t longest, const char* what) {
    std::string name;
    for (char c; ReadBytes(&c, 1, what), c != '\0';) {
      name.push_back(c);
      if (name.size() > longest) ThrowIn(path_, StrCat("OpenEXR ", what, " '", name.substr(0, 32), "...' is longer than ", longest, " characters"));
    }
    return name;
  }

 private:
  const std::filesystem::path& path_;
  std::ifstream in_;
  int64_t length_ = 0;
};

int32_t LittleEndian32(const std::string& bytes, size_t at) {
  const auto b = [&](size_t i) { return uint32_t{static_cast<unsigned char>(bytes[at + i])}; };
  return static_cast<int32_t>(b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24);
}

// The value size of OpenEXR's fixed-size attribute types. OpenEXR reads these (and
// chlist, preview) by their type, not by the declared size, so a size that disagrees
// would leave it reading the rest of the header out of step with this walk.
int64_t FixedSize(const std::string& type) {
  static const std::map<std::string, int64_t> kSizes = {
      {"box2i", 16},   {"box2f", 16},    {"compression", 1}, {"lineOrder", 1}, {"envmap", 1},
      {"deepImageState", 1}, {"float", 4}, {"double", 8},    {"int", 4},      {"rational", 8},
      {"timecode", 8}, {"keycode", 28},  {"tiledesc", 9},    {"v2i", 8},      {"v2f", 8},
      {"v2d", 16},     {"v3i", 12},      {"v3f", 12},        {"v3d", 24},     {"m33f", 36},
      {"m33d", 72},    {"m44f", 64},     {"m44d", 128},      {"chromaticities", 32}};
  const auto found = kSizes.find(type);
  return found == kSizes.end() ? -1 : found->second;
}

// The bytes a self-delimiting value takes as OpenEXR reads it; -1 where it is malformed.
int64_t ChannelListBytes(const std::string& v) {
  for (size_t at = 0; at < v.size();) {
    const size_t end = v.find('\0', at);
    if (end == std::string::npos) return -1;
    if (end == at) return static_cast<int64_t>(at + 1);  // the empty name ends the list
    at = end + 1 + 16;  // pixel type, pLinear + reserved, x and y sampling
  }
  return -1;
}

// A string vector: int32 length, then that many bytes, until the declared size.
bool StringVectorFits(const std::string& v) {
  for (size_t at = 0; at < v.size();) {
    if (at + 4 > v.size()) return false;
    const int32_t length = LittleEndian32(v, at);
    if (length < 0 || static_cast<int64_t>(v.size() - at - 4) < length) return false;
    at += 4 + static_cast<size_t>(length);
  }
  return true;
}

void CheckValue(const std::filesystem::path& path, const std::string& name, const std::string& type,
                const std::string& v) {
  const int64_t size = static_cast<int64_t>(v.size());
  const auto refuse = [&](const std::string& what) {
    ThrowIn(path, name, StrCat("OpenEXR attribute of type ", type, ": ", what));
  };
  if (const int64_t fixed = FixedSize(type); fixed >= 0 && size != fixed) {
    refuse(StrCat("declares ", size, " bytes; the type takes ", fixed));
  }
  if (type == "chlist" && ChannelListBytes(v) != size) refuse("the channel list does not end where its size says");
  if (type == "stringvector" && !StringVectorFits(v)) refuse("a string runs past the attribute's size");
  if (type == "preview") {
    // Width and height, then 4 bytes a pixel: OpenEXR allocates what they declare.
    // Unsigned 64 bits: two uint32 multiply to at most 2^64 - 2^33 + 1 (found by fuzzing
    // in signed 64 bits, where it overflowed).
    const uint64_t pixels = size >= 8 ? uint64_t{static_cast<uint32_t>(LittleEndian32(v, 0))} *
                                            uint64_t{static_cast<uint32_t>(LittleEndian32(v, 4))} : 0;
    if (size < 8 || (size - 8) % 4 != 0 || pixels != static_cast<uint64_t>(size - 8) / 4) {
      refuse("the preview's size does not match its width and height");
    }
  }
}

void CountDataWindow(const std::filesystem::path& path, const std::string& v, ExrHeaderFacts& facts) {
  // max - min + 1 in 64 bits: the corners are the file's numbers, any int32 each.
  const int64_t width = int64_t{LittleEndian32(v, 8)} - LittleEndian32(v, 0) + 1;
  const int64_t height = int64_t{LittleEndian32(v, 12)} - LittleEndian32(v, 4) + 1;
  if (width <= 0 || height <= 0) ThrowIn(path, "dataWindow", StrCat("is empty or inverted (", width, "x", height, ")"));
  facts.width = std::max(facts.width, width);
  facts.height = std::max(facts.height, height);
}

}  // namespace

ExrHeaderFacts ScanExrHeader(const std::filesystem::path& path) {
  HeaderReader reader(path);
  std::array<unsigned char, 4> magic{};
  reader.ReadBytes(magic.data(), magic.size(), "the magic number");
  if (magic != kMagic) ThrowIn(path, "is not an OpenEXR file (no OpenEXR magic number)");
  const uint32_t version = static_cast<uint32_t>(reader.ReadInt32("the version"));
  const size_t longest_name = (version & kLongNamesFlag) ? 255 : 31;
  const bool multipart = (version & kMultipartFlag) != 0;

  ExrHeaderFacts facts;
  for (bool part_open = false;;) {
    const std::string name = reader.ReadName(longest_name, "attribute name");
    if (name.empty()) {
      if (!part_open) break;  // an empty header: the end of a multi-part file's headers
      ++facts.parts;
      part_open = false;
      if (!multipart) break;
      continue;
    }
    part_open = true;
    const std::string type = reader.ReadName(longest_name, "attribute type");
    const int32_t size = reader.ReadInt32("an attribute size");
    if (size < 0 || size > reader.Remaining()) {
      ThrowIn(path, name, StrCat("OpenEXR attribute of type ", type, " declares ", size, " bytes, but ",
                                 reader.Remaining(), " bytes of the file remain"));
    }
    std::string value(static_cast<size_t>(size), '\0');  // at most the file's length
    reader.ReadBytes(value.data(), value.size(), "an attribute value");
    CheckValue(path, name, type, value);
    if (name == "dataWindow" && type == "box2i") CountDataWindow(path, value, facts);
  }
  if (facts.parts == 0) ThrowIn(path, "OpenEXR file has no header");
  return facts;
}

}  // namespace ulr
