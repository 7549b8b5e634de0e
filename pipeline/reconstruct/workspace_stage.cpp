#include "pipeline/reconstruct/workspace_stage.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string_view>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "pipeline/progress.h"

namespace ulr {
namespace {

// 64-bit FNV-1a: stable across compilers and runs (std::hash is neither), which is all
// a stamp needs; it guards against stale work, not against an adversary.
uint64_t Fnv1a(std::string_view text) {
  uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

std::string Hex(uint64_t value) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(value));
  return hex;
}

}  // namespace

WorkspaceStage::WorkspaceStage(const std::filesystem::path& workspace, std::string name, const std::string& inputs,
                               const WorkspaceStage* upstream, std::vector<StageTime>& times)
    : stamp_(workspace / (name + ".done")),
      name_(std::move(name)),
      // Each part ends in a newline, so no two different input lists run together into
      // the same text.
      key_(Hex(Fnv1a(StrCat(name_, "\n", ULR_VERSION, "\n", upstream ? upstream->key_ : "-", "\n", inputs)))),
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

}  // namespace ulr
