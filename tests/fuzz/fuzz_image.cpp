#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include <string>

#include "io/image/image.h"
#include "io/image/mask.h"

namespace ulr::fuzz {

// The first byte picks the extension (ulr picks the reader by the file's name, then its
// content among the formats it reads); the rest is the file. What a photo survey runs
// (EXIF header, then a decode in bands), then the decoder as masks use it (ReadMask
// decodes through ReadImage; ReadImageInfo is the header path all share), under a pixel limit small enough that
// a declared size the fuzzer grows costs the decoder nothing: the limit check is part
// of what is fuzzed.
int ImageFile(const uint8_t* data, size_t size) {
  static const char* const kExtensions[] = {".png", ".jpg", ".tif", ".exr", ".bmp", ".pgm"};
  if (size == 0) return 0;
  SetImagePixelLimit(1 << 16);
  const std::filesystem::path file = Scratch() / (std::string("image") + kExtensions[data[0] % 6]);
  WriteBytes(file, data + 1, size - 1);
  Answer([&] { ReadPhotoMetadata(file); });
  Answer([&] { CheckImageDecodes(file); });
  Answer([&] { ReadMask(file); });
  std::filesystem::remove(file);
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::ImageFile(data, size); }
#endif
