// Images as encoded bytes in memory (JPEG at a chosen quality, PNG), for what is
// shipped rather than read back by ulr: `ulr export-web`'s views and masks, and the
// round trip that shows what a browser will decode from them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ulr {

// 8-bit pixels, interleaved, top row first.
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<uint8_t> pixels;
};

// Baseline JPEG of an RGB (or grey) image at `quality` 1..100 (libjpeg's scale; 4:2:0
// chroma below 90, as browsers and cameras expect). Throws ulr::Error naming `what`.
std::string EncodeJpeg(const Image8& image, int quality, std::string_view what);
// Lossless PNG (1 to 4 channels).
std::string EncodePng(const Image8& image, std::string_view what);
// Decodes JPEG or PNG bytes (`what` names them in errors).
Image8 DecodeImageBytes(std::string_view bytes, std::string_view what);

}  // namespace ulr
