// The machine's memory, for limits sized to it (images, archives).
#pragma once

#include <unistd.h>

#include <cstdint>

namespace ulr {

// Physical memory in bytes; 8 GiB where the system does not say.
inline uint64_t PhysicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<uint64_t>(pages) * static_cast<uint64_t>(page) : uint64_t{8} << 30;
}

}  // namespace ulr
