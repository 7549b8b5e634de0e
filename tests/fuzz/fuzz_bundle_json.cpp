#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include "io/bundle/bundle.h"

namespace ulr::fuzz {

int BundleJson(const uint8_t* data, size_t size) {
  const std::filesystem::path dir = Scratch() / "bundle";
  std::filesystem::create_directories(dir);
  WriteBytes(dir / "bundle.json", data, size);
  Answer([&] { ReadBundle(dir); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::BundleJson(data, size); }
#endif
