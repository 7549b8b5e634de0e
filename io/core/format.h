// Numbers as reports print them.
#pragma once

#include <cstdio>
#include <string>

namespace ulr {

// `value` with exactly `digits` decimals: Fixed(0.38571, 3) == "0.386".
inline std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace ulr
