// Zip archives written by tests (libzip), with whatever members a case needs: a
// project, a hostile archive, a zip inside a zip. Link PkgConfig::LIBZIP.
#pragma once

#include <zip.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tests/text_files.h"

namespace ulr::testkit {

using ZipMembers = std::vector<std::pair<std::string, std::string>>;  // name, bytes

inline void WriteZip(const std::filesystem::path& file, const ZipMembers& members) {
  int error = 0;
  zip_t* z = zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  if (z == nullptr) throw std::runtime_error("zip_open failed: " + file.string());
  for (const auto& [name, bytes] : members) {
    // libzip reads the buffer at zip_close: the members outlive every source.
    zip_source_t* source = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    if (source == nullptr || zip_file_add(z, name.c_str(), source, ZIP_FL_OVERWRITE) < 0) {
      zip_source_free(source);
      zip_discard(z);
      throw std::runtime_error("cannot add " + name + " to " + file.string());
    }
  }
  if (zip_close(z) != 0) {
    zip_discard(z);
    throw std::runtime_error("zip_close failed: " + file.string());
  }
}

// The archive's bytes (written through `scratch`), for a zip held in memory or nested.
inline std::string ZipBytes(const std::filesystem::path& scratch, const ZipMembers& members) {
  WriteZip(scratch, members);
  std::string bytes = ReadText(scratch);
  std::filesystem::remove(scratch);
  return bytes;
}

}  // namespace ulr::testkit
