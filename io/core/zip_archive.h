// Reading members of a zip archive (libzip), with the guards an untrusted archive needs:
// member names are checked before use (no absolute paths, no "..") and sizes are
// capped before anything is inflated (a zip bomb states small and inflates huge).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace ulr {

class ZipArchive {
 public:
  // From a file, or from bytes held in memory (a zip inside a zip). `outer`: the archive
  // this one belongs to (it came from its member, or beside it in a project's tree),
  // whose inflate budget it then shares. `name` names the archive
  // in errors. Throws ulr::Error when it is not a zip.
  static ZipArchive Open(const std::filesystem::path& file, const ZipArchive* outer = nullptr);
  static ZipArchive FromBytes(std::string bytes, const std::string& name, const ZipArchive* outer = nullptr);
  ~ZipArchive();
  ZipArchive(ZipArchive&&) noexcept;
  ZipArchive& operator=(ZipArchive&&) noexcept;

  std::vector<std::string> Names() const;
  bool Has(const std::string& member) const;
  // The member's bytes. Throws ulr::Error naming the archive and member when it is
  // missing, unsafe (absolute, "..", backslashes), larger than `max_bytes`, or would
  // take what this archive and the ones nested in it inflate past their budget.
  std::string Read(const std::string& member, uint64_t max_bytes = kDefaultMaxBytes) const;
  const std::string& name() const { return name_; }
  // Bytes the archive (and those nested in it) may still inflate; LimitBudget lowers it.
  uint64_t BudgetLeft() const;
  void LimitBudget(uint64_t bytes);

  static constexpr uint64_t kDefaultMaxBytes = 4ull << 30;  // 4 GiB, per member
  // All members of an archive and of the archives nested in it together: a quarter of
  // this machine's memory (a zip bomb may state honest sizes and still inflate to more
  // than memory holds). At least 256 MiB.
  static uint64_t DefaultBudgetBytes();

 private:
  struct State;
  struct Budget {
    uint64_t left;
  };
  ZipArchive(std::unique_ptr<State> state, std::string name, std::shared_ptr<Budget> budget);
  std::unique_ptr<State> state_;
  std::string name_;
  std::shared_ptr<Budget> budget_;  // shared with the archives nested in this one
};

// True for a relative member path without "..", empty parts or backslashes.
bool IsSafeMemberName(const std::string& member);

}  // namespace ulr
