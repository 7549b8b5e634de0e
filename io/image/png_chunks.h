// The chunks of a PNG file, checked before libpng reads them.
//
// libpng allocates each chunk at the length the file declares (a 300-byte file can ask
// for 2 GB of tEXt) and inflates compressed text and colour profiles to whatever they
// hold, all inside OpenImageIO's open(), before any check of ours could run. So the
// chunk list is walked here first, bounded by the file's length, and compressed
// ancillary chunks are inflated into a counter, never into memory.
#pragma once

#include <cstdint>
#include <filesystem>

namespace ulr {

// What a compressed ancillary chunk (zTXt, iTXt, iCCP) may inflate to: far more than
// any caption or colour profile a camera or editor writes.
constexpr uint64_t kMaxPngInflatedChunkBytes = uint64_t{16} << 20;

// Throws ulr::Error naming the file and the chunk when a chunk's length runs past the
// end of the file or past PNG's 2^31-1, or a compressed chunk inflates past the limit.
void ScanPngChunks(const std::filesystem::path& path);

}  // namespace ulr
