#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include "io/ply/ply.h"

namespace ulr::fuzz {

int Ply(const uint8_t* data, size_t size) {
  const std::filesystem::path file = Scratch() / "mesh.ply";
  WriteBytes(file, data, size);
  for (const bool drop : {false, true}) {
    Answer([&] { ReadPly(file, PlyReadOptions{drop}); });
  }
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::Ply(data, size); }
#endif
