// Files that appear whole or not at all. Every file ulr writes goes through here:
// bundle.json, PLY meshes, COLMAP models, images, stamps, reports.
//
// The bytes go to a hidden staging file beside the target (same directory, so the
// final rename is atomic), are flushed and fsync'ed, and only then renamed over the
// target. A write error (full disk, file-size limit) throws ulr::Error naming the
// target; a failure or a kill before Commit() leaves the target as it was.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace ulr {

class AtomicFile {
 public:
  // Names the staging file; nothing is created until the first Append().
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the staging file unless Commit() succeeded.
  ~AtomicFile();

  void Append(std::string_view bytes);
  // For writers that build large outputs piecewise: append to buffer(), then call
  // FlushIfFull() now and then so memory stays bounded.
  std::string& buffer() { return buffer_; }
  void FlushIfFull();

  // For libraries that write a file by name (OpenImageIO): write to this path, which
  // keeps the target's extension, then Commit().
  const std::filesystem::path& staging_path() const { return staging_; }

  // Flushes, syncs and renames the staging file over the target.
  void Commit();

  const std::filesystem::path& target() const { return target_; }

 private:
  void Open();
  void Flush();
  [[noreturn]] void Fail(std::string_view what) const;

  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool committed_ = false;
};

// The whole of `bytes` as `path`, atomically (the common case of AtomicFile).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// The whole file; throws ulr::Error naming it when it is missing or unreadable.
std::string ReadWholeFile(const std::filesystem::path& path);

}  // namespace ulr
