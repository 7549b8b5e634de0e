#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include "io/colmap/colmap_model.h"

namespace ulr::fuzz {

int ColmapBinary(const uint8_t* data, size_t size) {
  const std::filesystem::path dir = WriteModelFiles(data, size, "binary", ".bin");
  Answer([&] { ReadColmapBinary(dir); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::ColmapBinary(data, size); }
#endif
