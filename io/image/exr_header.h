// The header of an OpenEXR file, checked before OpenEXR reads it.
//
// OpenEXR allocates each header attribute at the size the file declares (a 200-byte
// file can ask for gigabytes of string; a preview for width x height pixels) and sizes
// its chunk tables from the data window, all before any check of ours could run on the
// ImageSpec. So the header is walked here first, bounded by the file's own length, and
// every value is checked to take exactly the bytes OpenEXR will read for its type (a
// size that disagrees would put OpenEXR out of step with this walk).
#pragma once

#include <cstdint>
#include <filesystem>

namespace ulr {

struct ExrHeaderFacts {
  int64_t width = 0;   // the largest data window among the file's parts, in 64 bits
  int64_t height = 0;
  int parts = 0;
};

// Walks every attribute of every part's header. Throws ulr::Error naming the file and
// the attribute when a size is negative, runs past the end of the file or disagrees
// with its type, a name is longer than the format allows, or the header does not end.
ExrHeaderFacts ScanExrHeader(const std::filesystem::path& path);

}  // namespace ulr
