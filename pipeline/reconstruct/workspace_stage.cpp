#include "pipeline/reconstruct/workspace_stage.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string_view>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/hash.h"
#include "pipeline/progress.h"

namespace ulr {
namespace {

std::string Hex(uint64_t value) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(value));
  return hex;
}

// The inputs with the workspace's own absolute path replaced by a placeholder: a stage's
// arguments name files inside the workspace (COLMAP's database, its logs), and a
// workspace moved or copied elsewhere holds the same work. Only the absolute spelling,
// followed by a separator, is replaced: it cannot occur by accident in other text.
std::string WithoutWorkspacePath(std::string inputs, const std::filesystem::path& workspace) {
  std::filesystem::path absolute = std::filesystem::absolute(workspace).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();  // a trailing separator
  const std::string prefix = (absolute / "").string();
  const std::string placeholder = "<workspace>/";
  for (size_t at = inputs.find(prefix); at != std::string::npos; at = inputs.find(prefix, at + placeholder.size())) {
    inputs.replace(at, prefix.size(), placeholder);
  }
  return inputs;
}

}  // namespace

WorkspaceStage::WorkspaceStage(const std::filesystem::path& workspace, std::string name, const std::string& inputs,
                               const WorkspaceStage* upstream, std::vector<StageTime>& times)
    : stamp_(workspace / (name + ".done")),
      name_(std::move(name)),
      // Each part ends in a newline, so no two different input lists run together into
      // the same text.
      key_(Hex(Fnv1a64(StrCat(name_, "\n", ULR_VERSION, "\n", upstream ? upstream->key_ : "-", "\n",
                              WithoutWorkspacePath(inputs, workspace))))),
      times_(times),
      start_(std::chrono::steady_clock::now()) {}

bool WorkspaceStage::Done() const {
  std::ifstream in(stamp_);
  std::string previous;
  return in && std::getline(in, previous) && previous == key_;
}

void WorkspaceStage::Finish(bool reused) {
  if (!reused) WriteFileAtomically(stamp_, key_ + "\n");
  times_.push_back({name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(), reused});
  if (!Progress::Quiet()) {
    std::fprintf(stderr, "reconstruct: %s %s in %.1f s\n", name_.c_str(), reused ? "reused" : "done",
                 times_.back().seconds);
  }
}

std::string StageNote::Read() const {
  std::ifstream in(file_);
  std::string line;
  if (!in || !std::getline(in, line)) ThrowIn(file_, "cannot read this stage note (a damaged workspace: remove it to start over)");
  return line;
}

void StageNote::Write(const std::string& line) const { WriteFileAtomically(file_, line + "\n"); }

}  // namespace ulr
