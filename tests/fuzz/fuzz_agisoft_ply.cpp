#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include <string>

#include "io/agisoft/agisoft_project.h"

namespace ulr::fuzz {

int AgisoftPly(const uint8_t* data, size_t size) {
  const std::string ply(reinterpret_cast<const char*>(data), size);
  Answer([&] { ParseAgisoftPoints(ply, "points0.ply"); });
  Answer([&] { ParseAgisoftProjections(ply, "projections0.ply"); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::AgisoftPly(data, size); }
#endif
