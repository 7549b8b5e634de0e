// The one error channel of ulr's library code.
//
// Library functions throw ulr::Error with enough context to act on: the file, the
// field inside it, and what is wrong. `main` catches it once and exits non-zero.
#pragma once

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ulr {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Concatenates anything streamable into one string: StrCat("views[", i, "]").
template <typename... Args>
std::string StrCat(const Args&... args) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << args);
  return out.str();
}

// Throws "FILE: WHAT".
[[noreturn]] inline void ThrowIn(const std::filesystem::path& file, std::string_view what) {
  throw Error(StrCat(file.string(), ": ", what));
}

// Throws "FILE: FIELD: WHAT", e.g. "bundle.json: views[3].fx: must be > 0 (got -1)".
[[noreturn]] inline void ThrowIn(const std::filesystem::path& file, std::string_view field,
                                 std::string_view what) {
  throw Error(StrCat(file.string(), ": ", field, ": ", what));
}

}  // namespace ulr
