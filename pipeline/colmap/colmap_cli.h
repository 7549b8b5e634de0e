// The `colmap` command-line tool: finding it, knowing what it can do, running it with
// its output kept in a log file.
#pragma once

#include <filesystem>
#include <functional>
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

// How far a running COLMAP command is, read from its log as it grows: `count` gets each
// new line and the count so far and returns the new count (e.g. from "Processed file
// [12/66]"). Shown on stderr as a ulr::Progress line with an ETA.
struct LogProgress {
  std::string stage;
  size_t total = 0;
  std::function<size_t(const std::string& line, size_t done)> count;
};

// ulr drives COLMAP 3.8's options (Debian 12's). Older versions are refused with what to
// install; newer ones run with a warning on stderr, since option names do change.
void CheckColmapVersion(const ColmapInstallation& colmap);

// Runs `colmap COMMAND ARGS...`, stdout and stderr appended to `log`. Throws ulr::Error
// with the command, exit status, log path and its last lines when it fails.
void RunColmap(const ColmapInstallation& colmap, const std::string& command,
               const std::vector<std::string>& args, const std::filesystem::path& log,
               const LogProgress* progress = nullptr);

// LogProgress counters for COLMAP 3.8's log lines.
LogProgress FeatureExtractionProgress(size_t photos);  // "Processed file [i/n]"
LogProgress MatchingProgress(const std::string& stage, size_t blocks);  // "Matching block [..]" / "Processing image [i/n]"
LogProgress MappingProgress(size_t photos);            // "Registering image #id (n)"

}  // namespace ulr
