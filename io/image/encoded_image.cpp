#include "io/image/encoded_image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {
namespace {

void CheckImage8(const Image8& image, std::string_view what) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels) {
    throw Error(StrCat(what, ": refusing to encode an empty or inconsistent image"));
  }
}

// Encodes through OpenImageIO's writer for `format` ("x.jpg", "x.png") into memory.
std::string Encode(const Image8& image, const char* format, const OIIO::ImageSpec& spec, std::string_view what) {
  auto output = OIIO::ImageOutput::create(format);
  if (!output || !output->supports("ioproxy")) throw Error(StrCat(what, ": no in-memory writer for ", format));
  OIIO::Filesystem::IOVecOutput memory;
  output->set_ioproxy(&memory);
  if (!output->open(format, spec) || !output->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) ||
      !output->close()) {
    throw Error(StrCat(what, ": cannot encode: ", output->geterror()));
  }
  const std::vector<unsigned char>& bytes = memory.buffer();
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace

std::string EncodeJpeg(const Image8& image, int quality, std::string_view what) {
  CheckImage8(image, what);
  if (quality < 1 || quality > 100) throw Error(StrCat(what, ": JPEG quality must be 1..100, not ", quality));
  if (image.channels != 1 && image.channels != 3) throw Error(StrCat(what, ": a JPEG holds grey or RGB"));
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  spec.attribute("Compression", StrCat("jpeg:", quality));
  // Full-resolution colour at high quality (a small view's colour edges are a few pixels
  // wide), half resolution below, where the bytes matter more.
  spec.attribute("jpeg:subsampling", quality >= 90 ? "4:4:4" : "4:2:0");
  return Encode(image, "image.jpg", spec, what);
}

std::string EncodePng(const Image8& image, std::string_view what) {
  CheckImage8(image, what);
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  return Encode(image, "image.png", spec, what);
}

Image8 DecodeImageBytes(std::string_view bytes, std::string_view what) {
  const bool png = bytes.size() >= 8 && bytes.substr(1, 3) == "PNG";
  const bool jpeg = bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
                    static_cast<unsigned char>(bytes[1]) == 0xD8;
  if (!png && !jpeg) throw Error(StrCat(what, ": neither a PNG nor a JPEG"));
  OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
  auto input = OIIO::ImageInput::open(png ? "image.png" : "image.jpg", nullptr, &reader);
  if (!input) throw Error(StrCat(what, ": cannot decode: ", OIIO::geterror()));
  const OIIO::ImageSpec& spec = input->spec();
  Image8 image{spec.width, spec.height, spec.nchannels, {}};
  image.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    throw Error(StrCat(what, ": cannot decode: ", input->geterror()));
  }
  return image;
}

}  // namespace ulr
