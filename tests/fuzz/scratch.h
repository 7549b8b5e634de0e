// What the harnesses share: a scratch folder per fuzzing process (for parsers that read
// files), and the one answer bad input may get.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/core/error.h"

namespace ulr::fuzz {

inline std::filesystem::path Scratch() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = std::filesystem::temp_directory_path() / ("ulr-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline void WriteBytes(const std::filesystem::path& file, const uint8_t* data, size_t size) {
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
}

// The input cut into `parts` pieces at the byte 0x01 (missing pieces empty).
inline std::vector<std::string> SplitParts(const uint8_t* data, size_t size, size_t parts) {
  std::vector<std::string> out(parts);
  size_t k = 0;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0x01 && k + 1 < parts) {
      ++k;
      continue;
    }
    out[k].push_back(static_cast<char>(data[i]));
  }
  return out;
}

// Runs `parse`: a ulr::Error is bad input, named, the expected answer; anything else
// escapes to the fuzzer (or the replay test) as a finding.
template <typename Parse>
void Answer(Parse parse) {
  try {
    parse();
  } catch (const Error&) {
  }
}

// The input cut at 0x01 into a COLMAP model's cameras, images and points3D files (with
// extension `ext`) in the scratch folder `folder`, which is returned.
inline std::filesystem::path WriteModelFiles(const uint8_t* data, size_t size, const std::string& folder,
                                             const std::string& ext) {
  const std::filesystem::path dir = Scratch() / folder;
  std::filesystem::create_directories(dir);
  const std::vector<std::string> parts = SplitParts(data, size, 3);
  const char* names[] = {"cameras", "images", "points3D"};
  for (int i = 0; i < 3; ++i) std::ofstream(dir / (names[i] + ext), std::ios::binary | std::ios::trunc) << parts[i];
  return dir;
}

}  // namespace ulr::fuzz
