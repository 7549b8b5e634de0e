// Where paths lie against each other: an output must never lie inside an input.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ulr {

// Whether `inner` is `outer` or lies below it (after resolving links and ..; either may
// not exist yet). False where either cannot be resolved.
bool IsInsideFolder(const std::filesystem::path& inner, const std::filesystem::path& outer);
// The same by their components alone (paths already absolute and normal).
bool IsLexicallyInside(const std::filesystem::path& inner, const std::filesystem::path& outer);

// A path with the role it plays, for messages ("the photo folder", "--images").
using RolePath = std::pair<std::string, std::filesystem::path>;

// What is wrong with where outputs lie against inputs, one line each naming both: an
// output (or workspace) inside an input would write into what the user gave; an input
// inside an output could be replaced with it (--force). Empty paths are skipped.
std::vector<std::string> PlacementProblems(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs);
// Throws ulr::Error listing them, if any.
void ThrowIfMisplaced(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs);

}  // namespace ulr
