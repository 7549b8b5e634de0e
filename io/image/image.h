// Images in memory and on disk (through OpenImageIO).
//
// An Image holds interleaved float channels exactly as stored in the file, scaled to
// [0, 1] for integer formats; no colour conversion happens on read or write. Colour
// space is the caller's business: SrgbToLinear / LinearToSrgb convert explicitly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ulr {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> data;  // row-major, top row first, `channels` floats per pixel

  Image() = default;
  Image(int w, int h, int c, float fill = 0.0f)
      : width(w), height(h), channels(c), data(static_cast<size_t>(w) * h * c, fill) {}

  float& at(int x, int y, int c) { return data[(static_cast<size_t>(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const {
    return data[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  bool empty() const { return data.empty(); }
};

// Images are checked against a pixel limit before a pixel is decoded: a 389 KB PNG may
// declare 20000x20000 (1.6 GB as floats), and a render would fail far from the file.
// The default is sized to this machine's memory: an eighth of it, read as 4 float
// channels (24 GiB: 201 MP; a 45 MP photo needs 0.7 GiB).
uint64_t DefaultImagePixelLimit();
// Sets the limit for this process (0: the default); `ulr --max-image-megapixels`.
void SetImagePixelLimit(uint64_t pixels);
uint64_t ImagePixelLimit();

struct ImageInfo {
  int width = 0;
  int height = 0;
  int channels = 0;
};

// Reads the header only: size and channel count. Throws ulr::Error naming the file, also
// where the size passes the pixel limit (as every reader here does before decoding).
ImageInfo ReadImageInfo(const std::filesystem::path& path);

// What a photo's header says about the camera (EXIF, as OpenImageIO reads it).
struct PhotoMetadata {
  int width = 0;
  int height = 0;
  std::string make;              // EXIF Make / Model, empty when absent
  std::string model;
  double focal_length_mm = 0.0;  // EXIF FocalLength; 0 when absent
  // The focal length in pixels of this file, from FocalLength and the focal-plane
  // resolution (scaled when the file was resized), else from the 35 mm equivalent
  // (diagonal convention); 0 when the header does not say or says something absurd.
  double focal_length_px = 0.0;
  int orientation = 1;           // EXIF Orientation, 1 = as stored
  std::string capture_time;      // EXIF DateTimeOriginal[.SubsecTimeOriginal]; empty when absent
};
PhotoMetadata ReadPhotoMetadata(const std::filesystem::path& path);

// Decodes every pixel (in bands, so a large photo costs little memory) without keeping
// them. Throws ulr::Error naming the file when it is not an image, corrupt or truncated.
void CheckImageDecodes(const std::filesystem::path& path);

// The extensions of the photo formats ulr reads (lower case, with the dot), in the order a
// name without one is tried: .png .jpg .jpeg .tif .tiff .bmp. (OpenEXR, read too, holds
// float images, not photos.)
const std::vector<std::string>& PhotoExtensions();
// Whether `file` ends in one of them, in any case.
bool HasPhotoExtension(const std::filesystem::path& file);
// `base` with each of them appended, lower then upper case: IMG_1.png, IMG_1.PNG, IMG_1.jpg, ...
std::vector<std::filesystem::path> WithEachPhotoExtension(const std::filesystem::path& base);

// Reads the whole image. Throws ulr::Error naming the file when it is missing,
// unreadable or truncated.
Image ReadImage(const std::filesystem::path& path);

enum class PixelDepth { kUint8, kUint16, kFloat32 };

// Writes PNG/JPEG/TIFF/EXR by extension. Integer depths round to nearest after
// clamping to [0, 1], done here (not by the library) so output bytes are
// reproducible. Written to a temporary file and renamed: never half-written.
void WriteImage(const std::filesystem::path& path, const Image& image,
                PixelDepth depth = PixelDepth::kUint8);

// The camera's own pixel grid back from an image another program turned for display by
// its EXIF orientation `orientation` (1-8: 6 = shown turned 90 degrees clockwise, 8 =
// counter-clockwise, 3 = half a turn, 2/4/5/7 mirrored). Exact (pixels move, none are
// resampled). Throws ulr::Error for a code outside 1-8.
Image StoredFromDisplayed(const Image& displayed, int orientation);

// Resamples to width x height with OpenImageIO's default filter for the scale: when
// shrinking, Lanczos-3 over six output pixels (no aliasing), made separable here (the
// same result to float rounding, several times faster: every texture layer goes through
// it); when enlarging, OpenImageIO's resize itself. Channels are kept.
Image ResizeImage(const Image& image, int width, int height);

// The sRGB transfer functions (IEC 61966-2-1), per channel.
float SrgbToLinear(float encoded);
float LinearToSrgb(float linear);

// Linear RGBA (as renderers produce) -> sRGB-encoded RGB (as PNGs store it).
Image EncodeSrgb(const Image& linear_rgba);

// Quantizes [0, 1] to 8 bits, rounding to nearest; NaN maps to 0.
uint8_t QuantizeUnorm8(float value);

}  // namespace ulr
