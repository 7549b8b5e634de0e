// A fingerprint of bytes that is the same on every compiler and run (std::hash is
// neither): for stamps and duplicate checks, not against an adversary.
#pragma once

#include <cstdint>
#include <string_view>

namespace ulr {

// 64-bit FNV-1a.
constexpr uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash;
}

}  // namespace ulr
