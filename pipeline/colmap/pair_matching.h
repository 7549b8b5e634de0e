// Matching a given list of photo pairs with COLMAP's matches_importer, the way reconstruct's
// planned route and import-psz's triangulation both need it: in tenths (at least 100
// pairs each), since matches_importer logs one line per 1225 pairs and progress would
// otherwise stand still for minutes.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/colmap/colmap_cli.h"

namespace ulr {

// `args`: matches_importer's arguments but for --match_list_path (the database, SIFT
// matching options, "--match_type pairs"). Each tenth's list is written to
// WORKSPACE/matching_pairs_chunk.txt (removed at the end); the log (appended) is `log`;
// progress on stderr under `stage`. Throws ulr::Error as RunColmap does.
void MatchListedPairs(const ColmapInstallation& colmap, const std::vector<std::pair<std::string, std::string>>& pairs,
                      const std::vector<std::string>& args, const std::filesystem::path& workspace,
                      const std::filesystem::path& log, const std::string& stage);

}  // namespace ulr
