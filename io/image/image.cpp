#include "io/image/image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/memory.h"
#include "io/image/exr_header.h"
#include "io/image/png_chunks.h"

namespace ulr {
namespace {

std::atomic<uint64_t> pixel_limit{0};  // 0: the default

// ".JPG" and ".jpg" alike: readers and writers both choose by extension.
std::string LowercaseExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& ch : extension) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return extension;
}

// The image formats ulr reads, by file extension, and OpenImageIO's name for each.
struct Reader {
  const char* extension;
  const char* format;
  const char* description;
};
constexpr std::array<Reader, 7> kReaders = {{{".png", "png", "PNG"},
                                             {".jpg", "jpeg", "JPEG"},
                                             {".jpeg", "jpeg", "JPEG"},
                                             {".tif", "tiff", "TIFF"},
                                             {".tiff", "tiff", "TIFF"},
                                             {".bmp", "bmp", "BMP"},
                                             {".exr", "openexr", "OpenEXR"}}};

// OpenImageIO's error text on one line: codecs add a line per layer ("PNG read error:
// ...", "PNG library error"), and libtiff one per bad strip (a 242-byte file made
// thousands, found by fuzzing), which would break the one-line "FILE: what" message.
// The first few distinct lines are kept, in linear time, and the rest counted.
std::string LibraryError(const std::string& text) {
  constexpr size_t kKeptLines = 4;
  std::vector<std::string> kept;
  size_t left_out = 0;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (line.empty() || std::find(kept.begin(), kept.end(), line) != kept.end()) continue;
    if (kept.size() == kKeptLines) {
      ++left_out;
      continue;
    }
    kept.push_back(std::move(line));
  }
  std::string joined;
  for (const std::string& line : kept) {
    // A layer that repeats a line another layer says more fully adds nothing.
    const bool repeated = std::any_of(kept.begin(), kept.end(), [&](const std::string& other) {
      return other.size() > line.size() && other.find(line) != std::string::npos;
    });
    if (!repeated) joined += (joined.empty() ? "" : "; ") + line;
  }
  if (left_out > 0) joined += StrCat(" (and ", left_out, " more lines)");
  return joined.empty() ? "no reason given" : joined;
}

void CheckDeclaredPixels(const std::filesystem::path& path, int64_t width, int64_t height) {
  // In 64 bits: the header's numbers are the file's, not ours.
  const uint64_t pixels = static_cast<uint64_t>(std::max<int64_t>(width, 0)) * static_cast<uint64_t>(std::max<int64_t>(height, 0));
  if (pixels > ImagePixelLimit()) {
    ThrowIn(path, StrCat("declares ", width, "x", height, " pixels (", Fixed(static_cast<double>(pixels) / 1e6, 1),
                         " MP), more than the limit of ", Fixed(static_cast<double>(ImagePixelLimit()) / 1e6, 1),
                         " MP for this machine's memory; if the file is genuine, raise it with --max-image-megapixels"));
  }
}

// The reader for a file: its extension's, or another of ours where the content says so
// (a PNG saved as .jpg still reads). Never OpenImageIO's own fallback, which tries every
// reader it has (DICOM, camera raw, HEIF, FITS...) on a file its extension's refuses,
// each one more parser of a hostile header that ulr has no use for.
struct ChosenReader {
  std::unique_ptr<OIIO::ImageInput> input;  // not yet opened
  std::string_view format;                  // OpenImageIO's name for it: "png", "openexr"...
};

ChosenReader ChooseReader(const std::filesystem::path& path) {
  const std::string extension = LowercaseExtension(path);
  const auto named = std::find_if(kReaders.begin(), kReaders.end(), [&](const Reader& r) { return extension == r.extension; });
  if (named == kReaders.end()) {
    ThrowIn(path, "is not an image ulr reads (by its extension: .png, .jpg, .jpeg, .tif, .tiff, .bmp or .exr)");
  }
  // The extension's reader first, then the others, each once.
  std::vector<std::string_view> formats = {named->format};
  for (const Reader& r : kReaders) {
    if (std::find(formats.begin(), formats.end(), r.format) == formats.end()) formats.push_back(r.format);
  }
  for (std::string_view candidate : formats) {
    auto input = OIIO::ImageInput::create(candidate);
    if (input && input->valid_file(path.string())) return {std::move(input), candidate};
  }
  ThrowIn(path, StrCat("is not a ", named->description, " file (nor any other image format ulr reads)"));
}

std::unique_ptr<OIIO::ImageInput> OpenInput(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowIn(path, "image file does not exist");
  ChosenReader chosen = ChooseReader(path);
  std::unique_ptr<OIIO::ImageInput> input = std::move(chosen.input);
  // The formats whose libraries allocate what a header declares before we see it.
  if (chosen.format == "openexr") {
    const ExrHeaderFacts exr = ScanExrHeader(path);
    CheckDeclaredPixels(path, exr.width, exr.height);
  } else if (chosen.format == "png") {
    ScanPngChunks(path);
  }
  OIIO::ImageSpec spec;
  if (!input->open(path.string(), spec)) ThrowIn(path, StrCat("cannot read image: ", LibraryError(input->geterror())));
  CheckDeclaredPixels(path, spec.width, spec.height);
  if (spec.nchannels > 64) ThrowIn(path, StrCat("declares ", spec.nchannels, " channels"));
  return input;
}

}  // namespace

uint64_t DefaultImagePixelLimit() {
  constexpr uint64_t kBytesPerPixel = 4 * sizeof(float);
  return std::max<uint64_t>(PhysicalMemoryBytes() / 8 / kBytesPerPixel, uint64_t{16} << 20);  // never under 16 MP
}

void SetImagePixelLimit(uint64_t pixels) { pixel_limit = pixels; }

uint64_t ImagePixelLimit() {
  const uint64_t set = pixel_limit;
  return set > 0 ? set : DefaultImagePixelLimit();
}

ImageInfo ReadImageInfo(const std::filesystem::path& path) {
  auto input = OpenInput(path);
  const OIIO::ImageSpec& spec = input->spec();
  ImageInfo info{spec.width, spec.height, spec.nchannels};
  input->close();
  return info;
}

namespace {

// Millimetres per EXIF FocalPlaneResolutionUnit (2 inch, 3 cm, 4 mm, 5 micrometre).
double MillimetresPerResolutionUnit(int unit) {
  switch (unit) {
    case 3: return 10.0;
    case 4: return 1.0;
    case 5: return 1e-3;
    default: return 25.4;  // 2, and EXIF's default when the tag is missing
  }
}

double FocalLengthPixels(const OIIO::ImageSpec& spec, double focal_mm) {
  const double width = spec.width, height = spec.height;
  double focal_px = 0.0;
  const float x_resolution = spec.get_float_attribute("Exif:FocalPlaneXResolution", 0.0f);
  if (focal_mm > 0 && x_resolution > 0) {
    const double unit_mm = MillimetresPerResolutionUnit(spec.get_int_attribute("Exif:FocalPlaneResolutionUnit", 2));
    focal_px = focal_mm * x_resolution / unit_mm;
    // The resolution describes the sensor's full-size image; a resized file keeps it.
    const int sensor_width = spec.get_int_attribute("Exif:PixelXDimension", 0);
    if (sensor_width > 0 && sensor_width != spec.width) focal_px *= width / sensor_width;
  } else if (const int f35 = spec.get_int_attribute("Exif:FocalLengthIn35mmFilm", 0); f35 > 0) {
    focal_px = f35 * std::hypot(width, height) / std::hypot(36.0, 24.0);
  }
  // Between a 170-degree fisheye and a 6-degree telephoto; anything else is a bad tag.
  const double longest = std::max(width, height);
  return focal_px > 0.05 * longest && focal_px < 20.0 * longest ? focal_px : 0.0;
}

}  // namespace

PhotoMetadata ReadPhotoMetadata(const std::filesystem::path& path) {
  auto input = OpenInput(path);
  const OIIO::ImageSpec& spec = input->spec();
  PhotoMetadata m;
  m.width = spec.width;
  m.height = spec.height;
  m.make = spec.get_string_attribute("Make");
  m.model = spec.get_string_attribute("Model");
  m.focal_length_mm = std::max(0.0f, spec.get_float_attribute("Exif:FocalLength", 0.0f));
  m.focal_length_px = FocalLengthPixels(spec, m.focal_length_mm);
  m.orientation = spec.get_int_attribute("Orientation", 1);
  // "YYYY:MM:DD HH:MM:SS" sorts as text; the sub-seconds order a burst.
  m.capture_time = spec.get_string_attribute("Exif:DateTimeOriginal");
  if (!m.capture_time.empty()) {
    const std::string subsec = spec.get_string_attribute("Exif:SubsecTimeOriginal");
    if (!subsec.empty()) m.capture_time += "." + subsec;
  }
  input->close();
  return m;
}

void CheckImageDecodes(const std::filesystem::path& path) {
  auto input = OpenInput(path);
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) ThrowIn(path, "image has no pixels");
  constexpr int kBand = 256;
  std::vector<uint8_t> band(static_cast<size_t>(spec.scanline_bytes(true)) * kBand);
  for (int y = spec.y; y < spec.y + spec.height; y += kBand) {
    const int end = std::min(y + kBand, spec.y + spec.height);
    if (!input->read_scanlines(0, 0, y, end, 0, 0, spec.nchannels, spec.format, band.data()) ||
        input->has_error()) {
      ThrowIn(path, StrCat("cannot decode image (corrupt or truncated?): ", LibraryError(input->geterror())));
    }
  }
  input->close();
}

const std::vector<std::string>& PhotoExtensions() {
  static const std::vector<std::string> extensions = [] {
    std::vector<std::string> out;
    for (const Reader& r : kReaders) {
      if (std::string_view(r.format) != "openexr") out.emplace_back(r.extension);
    }
    return out;
  }();
  return extensions;
}

bool HasPhotoExtension(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::vector<std::string>& known = PhotoExtensions();
  return std::find(known.begin(), known.end(), extension) != known.end();
}

std::vector<std::filesystem::path> WithEachPhotoExtension(const std::filesystem::path& base) {
  std::vector<std::filesystem::path> out;
  for (const std::string& lower : PhotoExtensions()) {
    std::string upper = lower;
    std::transform(upper.begin(), upper.end(), upper.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    for (const std::string& extension : {lower, upper}) {
      std::filesystem::path candidate = base;
      candidate += extension;
      out.push_back(std::move(candidate));
    }
  }
  return out;
}

Image ReadImage(const std::filesystem::path& path) {
  auto input = OpenInput(path);
  const OIIO::ImageSpec& spec = input->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    ThrowIn(path, "image has no pixels");
  }
  Image image(spec.width, spec.height, spec.nchannels);
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.data.data()) ||
      input->has_error()) {
    ThrowIn(path, StrCat("cannot decode image: ", LibraryError(input->geterror())));
  }
  input->close();
  return image;
}

void WriteImage(const std::filesystem::path& path, const Image& image, PixelDepth depth) {
  if (image.empty() || image.width <= 0 || image.height <= 0 ||
      image.data.size() != static_cast<size_t>(image.width) * image.height * image.channels) {
    ThrowIn(path, "refusing to write an empty or inconsistent image");
  }
  AtomicFile file(path);
  auto output = OIIO::ImageOutput::create(path.string());
  if (!output) ThrowIn(path, StrCat("no image writer for this extension: ", LibraryError(OIIO::geterror())));

  OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
  std::vector<uint8_t> bytes8;
  std::vector<uint16_t> bytes16;
  const void* pixels = image.data.data();
  if (depth == PixelDepth::kUint8) {
    bytes8.resize(image.data.size());
    std::transform(image.data.begin(), image.data.end(), bytes8.begin(), QuantizeUnorm8);
    pixels = bytes8.data();
  } else if (depth == PixelDepth::kUint16) {
    type = OIIO::TypeDesc::UINT16;
    bytes16.resize(image.data.size());
    std::transform(image.data.begin(), image.data.end(), bytes16.begin(), [](float v) {
      if (!(v > 0.0f)) return uint16_t{0};
      return static_cast<uint16_t>(std::lround(std::min(v, 1.0f) * 65535.0f));
    });
    pixels = bytes16.data();
  } else {
    type = OIIO::TypeDesc::FLOAT;
  }

  OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
  const std::string extension = LowercaseExtension(path);
  if (extension == ".jpg" || extension == ".jpeg") spec.attribute("Compression", "jpeg:95");
  // Encoded into memory where the writer allows it (PNG, JPEG, EXR, TIFF do), so the
  // bytes reach the disk through AtomicFile, whose write errors are checked: OpenImageIO's
  // own file writes do not report a full disk.
  OIIO::Filesystem::IOVecOutput memory;
  const bool in_memory = output->supports("ioproxy");
  if (in_memory) output->set_ioproxy(&memory);
  if (!output->open(in_memory ? path.string() : file.staging_path().string(), spec) ||
      !output->write_image(type, pixels) || !output->close()) {
    ThrowIn(path, StrCat("cannot write image: ", LibraryError(output->geterror())));
  }
  if (in_memory) {
    const std::vector<unsigned char>& bytes = memory.buffer();
    file.Append({reinterpret_cast<const char*>(bytes.data()), bytes.size()});
  }
  file.Commit();
}

Image StoredFromDisplayed(const Image& displayed, int orientation) {
  if (orientation < 1 || orientation > 8) throw Error(StrCat("EXIF orientation ", orientation, " is not 1-8"));
  const bool transposed = orientation >= 5;  // the display swapped width and height
  const int w = transposed ? displayed.height : displayed.width;  // the stored grid
  const int h = transposed ? displayed.width : displayed.height;
  Image stored(w, h, displayed.channels);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // Where the display put stored pixel (x, y).
      int u = x, v = y;
      switch (orientation) {
        case 2: u = w - 1 - x; break;
        case 3: u = w - 1 - x; v = h - 1 - y; break;
        case 4: v = h - 1 - y; break;
        case 5: u = y; v = x; break;
        case 6: u = h - 1 - y; v = x; break;
        case 7: u = h - 1 - y; v = w - 1 - x; break;
        case 8: u = y; v = w - 1 - x; break;
        default: break;
      }
      for (int c = 0; c < displayed.channels; ++c) stored.at(x, y, c) = displayed.at(u, v, c);
    }
  }
  return stored;
}

namespace {

// One output pixel's taps along an axis: the inputs from `first` on (clamped to the edge,
// as OpenImageIO reads past it) and their normalized weights.
struct ResampleTaps {
  std::vector<int> index;
  std::vector<float> weight;
};

// Lanczos-3 over six output pixels, stretched by the shrink factor, centred on each
// output pixel's centre in input coordinates: OpenImageIO's filter for shrinking.
std::vector<ResampleTaps> Lanczos3Taps(int in, int out) {
  constexpr double kPi = std::numbers::pi;
  const double scale = static_cast<double>(in) / out, width = 6.0 * scale;
  std::vector<ResampleTaps> taps(static_cast<size_t>(out));
  for (int o = 0; o < out; ++o) {
    const double center = (o + 0.5) * scale;
    const int lo = static_cast<int>(std::floor(center - 0.5 * width));
    const int hi = static_cast<int>(std::ceil(center + 0.5 * width));
    ResampleTaps& t = taps[static_cast<size_t>(o)];
    double sum = 0.0;
    std::vector<double> weights;
    for (int i = lo; i < hi; ++i) {
      const double x = 6.0 * (i + 0.5 - center) / width;  // in output pixels, [-3, 3]
      double w = 0.0;
      if (std::abs(x) < 3.0) {
        w = x == 0.0 ? 1.0 : 3.0 * std::sin(kPi * x) * std::sin(kPi * x / 3.0) / (kPi * kPi * x * x);
      }
      if (w == 0.0) continue;
      t.index.push_back(std::clamp(i, 0, in - 1));
      weights.push_back(w);
      sum += w;
    }
    for (const double w : weights) t.weight.push_back(static_cast<float>(w / sum));
  }
  return taps;
}

// Separable: along x into a width x image.height image, then along y.
Image ShrinkLanczos3(const Image& image, int width, int height) {
  const int c = image.channels;
  const std::vector<ResampleTaps> along_x = Lanczos3Taps(image.width, width), along_y = Lanczos3Taps(image.height, height);
  Image rows(width, image.height, c);
  for (int y = 0; y < image.height; ++y) {
    const float* in = &image.data[static_cast<size_t>(y) * image.width * c];
    float* out = &rows.data[static_cast<size_t>(y) * width * c];
    for (int x = 0; x < width; ++x) {
      const ResampleTaps& t = along_x[static_cast<size_t>(x)];
      for (int k = 0; k < c; ++k) {
        float acc = 0.0f;
        for (size_t j = 0; j < t.index.size(); ++j) acc += t.weight[j] * in[static_cast<size_t>(t.index[j]) * c + k];
        out[x * c + k] = acc;
      }
    }
  }
  Image out(width, height, c, 0.0f);
  const size_t row = static_cast<size_t>(width) * c;
  for (int y = 0; y < height; ++y) {
    const ResampleTaps& t = along_y[static_cast<size_t>(y)];
    float* o = &out.data[static_cast<size_t>(y) * row];
    for (size_t j = 0; j < t.index.size(); ++j) {
      const float* r = &rows.data[static_cast<size_t>(t.index[j]) * row];
      const float w = t.weight[j];
      for (size_t i = 0; i < row; ++i) o[i] += w * r[i];
    }
  }
  return out;
}

}  // namespace

Image ResizeImage(const Image& image, int width, int height) {
  if (width <= 0 || height <= 0) throw Error("ResizeImage: target size must be positive");
  if (width == image.width && height == image.height) return image;
  if (width <= image.width && height <= image.height) return ShrinkLanczos3(image, width, height);
  const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
  const OIIO::ImageBuf source(spec, const_cast<float*>(image.data.data()));
  const OIIO::ImageBuf resized =
      OIIO::ImageBufAlgo::resize(source, "", 0.0f, OIIO::ROI(0, width, 0, height, 0, 1, 0, image.channels));
  if (resized.has_error()) throw Error(StrCat("cannot resize image: ", LibraryError(resized.geterror())));
  Image out(width, height, image.channels);
  resized.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, image.channels), OIIO::TypeDesc::FLOAT,
                     out.data.data());
  return out;
}

float SrgbToLinear(float encoded) {
  if (encoded <= 0.04045f) return encoded / 12.92f;
  return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

float LinearToSrgb(float linear) {
  if (!(linear > 0.0f)) return 0.0f;  // also maps NaN to black
  if (linear <= 0.0031308f) return 12.92f * linear;
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

Image EncodeSrgb(const Image& rgba) {
  if (rgba.channels != 4) throw Error("EncodeSrgb: expected an RGBA image");
  Image out(rgba.width, rgba.height, 3);
  for (size_t p = 0, q = 0; p < rgba.data.size(); p += 4) {
    for (int c = 0; c < 3; ++c) out.data[q++] = LinearToSrgb(rgba.data[p + c]);
  }
  return out;
}

uint8_t QuantizeUnorm8(float value) {
  if (!(value > 0.0f)) return 0;
  if (value >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(value * 255.0f));
}

}  // namespace ulr
