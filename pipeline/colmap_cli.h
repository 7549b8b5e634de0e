// The `colmap` command-line tool: finding it, knowing what it can do, running it with
// its output kept in a log file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ulr {

struct ColmapInstallation {
  std::filesystem::path executable;  // resolved through PATH (or $ULR_COLMAP)
  std::string version;               // e.g. "3.8"
  bool cuda = false;                 // dense stereo (patch_match_stereo) is available
  std::string banner;                // the first lines of `colmap -h`
};

// Finds colmap and reads its capability line ("COLMAP 3.8 ... with/without CUDA").
// Throws ulr::Error naming what to install when it is missing.
ColmapInstallation FindColmap();

// Runs `colmap COMMAND ARGS...`, stdout and stderr appended to `log`. Throws ulr::Error
// with the command, exit status, log path and its last lines when it fails.
void RunColmap(const ColmapInstallation& colmap, const std::string& command,
               const std::vector<std::string>& args, const std::filesystem::path& log);

}  // namespace ulr
