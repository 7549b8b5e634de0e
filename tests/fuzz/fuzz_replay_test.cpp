// Every committed corpus input through its harness, in every build (no clang needed):
// inputs that once crashed a parser stay fixed, and the seeds keep parsing as they did.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/fuzz/harnesses.h"
#include "tests/text_files.h"

namespace {

namespace fs = std::filesystem;

TEST(FuzzReplay, EveryCorpusInputIsAnsweredWithoutACrash) {
  const fs::path corpora = fs::path(ULR_SOURCE_DIR) / "tests/fuzz/corpus";
  for (const ulr::fuzz::Harness& h : ulr::fuzz::Harnesses()) {
    size_t inputs = 0;
    for (const auto& entry : fs::directory_iterator(corpora / h.name)) {
      const std::string bytes = ulr::testkit::ReadText(entry.path());
      // A harness lets only ulr::Error go; anything else escaping fails here.
      EXPECT_NO_THROW(h.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size())) << entry.path();
      ++inputs;
    }
    EXPECT_GT(inputs, 0u) << "no corpus for " << h.name;
  }
}

}  // namespace
