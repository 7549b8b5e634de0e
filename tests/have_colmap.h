// Whether the `colmap` tool is installed: tests that run it skip (with a message) where not.
#pragma once

#include <cstdlib>

namespace ulr::testkit {

inline bool HaveColmap() { return std::system("command -v colmap > /dev/null 2>&1") == 0; }

}  // namespace ulr::testkit
