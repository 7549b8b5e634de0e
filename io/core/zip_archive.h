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
  // From a file, or from bytes held in memory (a zip inside a zip). `name` names the
  // archive in errors. Throws ulr::Error when it is not a zip.
  static ZipArchive Open(const std::filesystem::path& file);
  static ZipArchive FromBytes(std::string bytes, const std::string& name);
  ~ZipArchive();
  ZipArchive(ZipArchive&&) noexcept;
  ZipArchive& operator=(ZipArchive&&) noexcept;

  std::vector<std::string> Names() const;
  bool Has(const std::string& member) const;
  // The member's bytes. Throws ulr::Error naming the archive and member when it is
  // missing, unsafe (absolute, "..", backslashes), or larger than `max_bytes`.
  std::string Read(const std::string& member, uint64_t max_bytes = kDefaultMaxBytes) const;
  const std::string& name() const { return name_; }

  static constexpr uint64_t kDefaultMaxBytes = 4ull << 30;  // 4 GiB

 private:
  struct State;
  explicit ZipArchive(std::unique_ptr<State> state, std::string name);
  std::unique_ptr<State> state_;
  std::string name_;
};

// True for a relative member path without "..", empty parts or backslashes.
bool IsSafeMemberName(const std::string& member);

}  // namespace ulr
