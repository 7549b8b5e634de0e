#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include <string>

#include "io/core/zip_archive.h"

namespace ulr::fuzz {

int Zip(const uint8_t* data, size_t size) {
  // Every member read, and archives inside read in turn, within a budget that keeps a
  // run in memory (the budget guard itself is what a bomb meets).
  const auto read_all = [](const ZipArchive& zip, int depth, auto& self) -> void {
    for (const std::string& name : zip.Names()) {
      try {
        const std::string bytes = zip.Read(name, uint64_t{1} << 20);
        if (depth < 2 && name.size() > 4 && name.substr(name.size() - 4) == ".zip") {
          self(ZipArchive::FromBytes(bytes, zip.name() + ":" + name, &zip), depth + 1, self);
        }
      } catch (const Error&) {
      }
    }
  };
  try {
    ZipArchive zip = ZipArchive::FromBytes(std::string(reinterpret_cast<const char*>(data), size), "fuzz.psz");
    zip.LimitBudget(uint64_t{4} << 20);
    read_all(zip, 0, read_all);
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::Zip(data, size); }
#endif
