// One resumable step of `ulr reconstruct`'s workspace (features, matching, mapping, ...).
//
// A stage's key hashes what it was given (its own inputs: arguments, tool versions) and
// the key of the stage it builds on, so a change anywhere upstream reruns everything
// after it without naming what to delete. WORKSPACE/NAME.done holds the key of the last
// finished run; Done() says whether it matches. Paths inside the workspace, spelled
// absolute in the inputs, enter the key relative to it: a moved or copied workspace
// is reused.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ulr {

struct StageTime {
  std::string stage;
  double seconds;
  bool reused;  // skipped: done before with the same inputs
};

class WorkspaceStage {
 public:
  // `upstream`: the stage whose output this one reads (nullptr for the first). The
  // clock starts here; Finish() records the time into `times`.
  WorkspaceStage(const std::filesystem::path& workspace, std::string name, const std::string& inputs,
                 const WorkspaceStage* upstream, std::vector<StageTime>& times);

  // True when the stamp holds this stage's key: its outputs are from these inputs.
  bool Done() const;
  // Records the time, prints it unless quiet and, unless `reused`, stamps the key.
  void Finish(bool reused);

  const std::string& key() const { return key_; }

 private:
  std::filesystem::path stamp_;
  std::string name_, key_;
  std::vector<StageTime>& times_;
  std::chrono::steady_clock::time_point start_;
};

// One line a stage leaves beside its outputs saying what it did, so that a reused stage
// reports what the run that made it reported.
class StageNote {
 public:
  explicit StageNote(std::filesystem::path file) : file_(std::move(file)) {}
  bool Exists() const { return std::filesystem::exists(file_); }
  std::string Read() const;                   // its line; throws ulr::Error naming the file when unreadable
  void Write(const std::string& line) const;  // atomically

 private:
  std::filesystem::path file_;
};

}  // namespace ulr
