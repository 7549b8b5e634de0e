#include "io/image/png_chunks.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {
namespace {

constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

uint32_t BigEndian32(const unsigned char* b) {
  return uint32_t{b[0]} << 24 | uint32_t{b[1]} << 16 | uint32_t{b[2]} << 8 | uint32_t{b[3]};
}

// Bytes `compressed` inflates to, counted in a small buffer; stops past `limit`.
// Malformed zlib data counts what inflated before the error (libpng refuses the rest).
uint64_t InflatedBytes(const std::string& compressed, uint64_t limit) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return 0;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  z.avail_in = static_cast<uInt>(compressed.size());
  std::array<Bytef, 1 << 16> out;
  uint64_t total = 0;
  for (int status = Z_OK; status == Z_OK && total <= limit;) {
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    status = inflate(&z, Z_NO_FLUSH);
    total += out.size() - z.avail_out;
    if (status == Z_BUF_ERROR && z.avail_in == 0) break;
  }
  inflateEnd(&z);
  return total;
}

// Where the zlib stream starts in a compressed ancillary chunk's data; npos if it has none.
size_t CompressedStart(const std::string& type, const std::string& data) {
  const size_t keyword_end = data.find('\0');
  if (keyword_end == std::string::npos) return std::string::npos;
  if (type == "zTXt" || type == "iCCP") return keyword_end + 2;  // keyword\0, method
  // iTXt: keyword\0, flag, method, language\0, translated keyword\0, text.
  if (keyword_end + 1 >= data.size() || data[keyword_end + 1] != 1) return std::string::npos;  // not compressed
  const size_t language_end = data.find('\0', keyword_end + 3);
  if (language_end == std::string::npos) return std::string::npos;
  const size_t translated_end = data.find('\0', language_end + 1);
  return translated_end == std::string::npos ? std::string::npos : translated_end + 1;
}

}  // namespace

void ScanPngChunks(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowIn(path, "cannot open PNG file");
  in.seekg(0, std::ios::end);
  const int64_t length = static_cast<int64_t>(in.tellg());
  in.seekg(0);
  std::array<unsigned char, 8> signature{};
  if (!in.read(reinterpret_cast<char*>(signature.data()), signature.size()) || signature != kSignature) {
    ThrowIn(path, "is not a PNG file (no PNG signature)");
  }
  for (int index = 0;; ++index) {
    std::array<unsigned char, 8> head{};
    if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) {
      ThrowIn(path, StrCat("PNG file ends before its IEND chunk (after ", index, " chunks)"));
    }
    const uint32_t data_length = BigEndian32(head.data());
    const std::string type(reinterpret_cast<const char*>(head.data() + 4), 4);
    const int64_t remaining = length - static_cast<int64_t>(in.tellg());
    if (data_length > 0x7fffffffu || int64_t{data_length} + 4 > remaining) {
      ThrowIn(path, StrCat("PNG chunk ", index, " (", type, ") declares ", data_length, " bytes, but ",
                           std::max<int64_t>(remaining - 4, 0), " bytes of the file remain"));
    }
    if (type == "IEND") return;
    if (type == "zTXt" || type == "iTXt" || type == "iCCP") {
      std::string data(data_length, '\0');  // at most the file's length
      in.read(data.data(), data_length);
      const size_t start = CompressedStart(type, data);
      if (start != std::string::npos && start < data.size() &&
          InflatedBytes(data.substr(start), kMaxPngInflatedChunkBytes) > kMaxPngInflatedChunkBytes) {
        ThrowIn(path, StrCat("PNG chunk ", index, " (", type, ") inflates to more than ",
                             kMaxPngInflatedChunkBytes >> 20, " MiB (a decompression bomb?)"));
      }
      in.seekg(4, std::ios::cur);  // its CRC
    } else {
      in.seekg(int64_t{data_length} + 4, std::ios::cur);
    }
  }
}

}  // namespace ulr
