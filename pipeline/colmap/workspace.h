// Where COLMAP's work files go and how many threads its tools get: the same for every
// command that runs COLMAP (reconstruct, import-psz).
#pragma once

#include <filesystem>

namespace ulr {

// `requested` if given, else OUTPUT.workspace beside the output (absolute, so that
// COLMAP's logs name it fully).
std::filesystem::path WorkspacePath(const std::filesystem::path& output, const std::filesystem::path& requested = {});
// WorkspacePath, created if missing.
std::filesystem::path PrepareWorkspace(const std::filesystem::path& output, const std::filesystem::path& requested = {});

// `requested` if positive, else every core the machine has (at least 1).
int WorkerThreads(int requested);

}  // namespace ulr
