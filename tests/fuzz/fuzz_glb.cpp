#include "tests/fuzz/harnesses.h"

#include <string>

#include "io/gltf/glb.h"
#include "tests/fuzz/scratch.h"

namespace ulr::fuzz {

int Glb(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Answer([&] { ParseGlb(bytes, "proxy.glb"); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::Glb(data, size); }
#endif
