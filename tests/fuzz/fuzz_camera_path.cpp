#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include "io/bundle/camera_path.h"

namespace ulr::fuzz {

int CameraPath(const uint8_t* data, size_t size) {
  const std::filesystem::path file = Scratch() / "path.json";
  WriteBytes(file, data, size);
  Answer([&] { ReadCameraPath(file); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::CameraPath(data, size); }
#endif
