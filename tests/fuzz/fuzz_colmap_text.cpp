#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include "io/colmap/colmap_model.h"

namespace ulr::fuzz {

int ColmapText(const uint8_t* data, size_t size) {
  const std::filesystem::path dir = WriteModelFiles(data, size, "text", ".txt");
  Answer([&] { ReadColmapText(dir); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::ColmapText(data, size); }
#endif
