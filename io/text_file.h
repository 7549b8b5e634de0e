// Small text files (JSON) written whole or not at all.
#pragma once

#include <filesystem>
#include <string_view>

namespace ulr {

// Writes `text` to a temporary file beside `path`, then renames it into place.
// Throws ulr::Error naming the file; never leaves a half-written file behind.
void WriteTextFile(const std::filesystem::path& path, std::string_view text);

}  // namespace ulr
