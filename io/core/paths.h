// Where paths lie against each other: an output must never lie inside an input.
#pragma once

#include <filesystem>

namespace ulr {

// Whether `inner` is `outer` or lies below it (after resolving links and ..; either may
// not exist yet). False where either cannot be resolved.
bool IsInsideFolder(const std::filesystem::path& inner, const std::filesystem::path& outer);

}  // namespace ulr
