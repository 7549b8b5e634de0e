// PNG files written byte by byte, for readers' tests: what a hostile file shows them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ulr::testkit {

struct PngChunk {
  std::string type;     // "tEXt", "zTXt"...
  std::string data;
  int64_t declared = -1;  // the length written in the file; -1: the data's own
};

// A PNG that is only a header declaring `width` x `height`, the chunks given, and a
// token IDAT: what a decompression bomb or a hostile chunk shows a reader.
inline void WritePngHeaderOnly(const std::filesystem::path& file, uint32_t width, uint32_t height,
                               const std::vector<PngChunk>& extra = {}) {
  const auto crc32 = [](const std::string& bytes) {
    uint32_t crc = 0xffffffffu;
    for (const unsigned char b : bytes) {
      crc ^= b;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
  };
  const auto be32 = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data, int64_t declared = -1) {
    const uint32_t length = static_cast<uint32_t>(declared >= 0 ? declared : static_cast<int64_t>(data.size()));
    return be32(length) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};  // 8-bit grey
  std::ofstream out(file, std::ios::binary);
  out << std::string("\x89PNG\r\n\x1a\n", 8) << chunk("IHDR", ihdr);
  for (const PngChunk& c : extra) out << chunk(c.type, c.data, c.declared);
  out << chunk("IDAT", std::string(8, '\0')) << chunk("IEND", "");
}

}  // namespace ulr::testkit
