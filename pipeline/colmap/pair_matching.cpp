#include "pipeline/colmap/pair_matching.h"

#include <algorithm>
#include <cstddef>

#include "io/core/atomic_file.h"
#include "pipeline/progress.h"

namespace ulr {
namespace fs = std::filesystem;

void MatchListedPairs(const ColmapInstallation& colmap, const std::vector<std::pair<std::string, std::string>>& pairs,
                      const std::vector<std::string>& args, const fs::path& workspace, const fs::path& log,
                      const std::string& stage) {
  const size_t chunk = std::max<size_t>(100, (pairs.size() + 9) / 10);
  const fs::path list = workspace / "matching_pairs_chunk.txt";
  Progress progress(stage, pairs.size());
  for (size_t begin = 0; begin < pairs.size(); begin += chunk) {
    const size_t end = std::min(begin + chunk, pairs.size());
    std::string text;
    for (size_t k = begin; k < end; ++k) text += pairs[k].first + " " + pairs[k].second + "\n";
    WriteFileAtomically(list, text);
    std::vector<std::string> with_list = args;
    with_list.insert(with_list.end(), {"--match_list_path", list.string()});
    RunColmap(colmap, "matches_importer", with_list, log);
    progress.Advance(end - begin);
  }
  fs::remove(list);
}

}  // namespace ulr
