#include "io/core/atomic_file.h"

#include <unistd.h>  // fsync: a renamed file must not be empty after a power cut

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "io/core/atomic_directory.h"
#include "io/core/error.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

constexpr size_t kFlushBytes = 1 << 20;

// Hidden, unique per process and call, and with the target's extension so that
// writers choosing a format by extension (OpenImageIO) pick the right one.
fs::path StagingPathFor(const fs::path& target) {
  static std::atomic<uint64_t> counter{0};
  return target.parent_path() / StrCat(".", target.stem().string(), ".partial-", ::getpid(), "-",
                                       counter.fetch_add(1), target.extension().string());
}

}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)), staging_(StagingPathFor(target_)) {}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) {
    std::error_code ignored;
    fs::remove(staging_, ignored);
  }
}

void AtomicFile::Open() {
  // "x": fail rather than clobber a file that happens to have the name.
  file_ = std::fopen(staging_.c_str(), "wbx");
  if (file_ == nullptr) Fail("cannot create the staging file");
}

void AtomicFile::Append(std::string_view bytes) {
  buffer_.append(bytes);
  FlushIfFull();
}

void AtomicFile::FlushIfFull() {
  if (buffer_.size() >= kFlushBytes) Flush();
}

void AtomicFile::Flush() {
  if (file_ == nullptr) Open();
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    Fail("cannot write");
  }
  buffer_.clear();
}

void AtomicFile::Commit() {
  std::error_code ec;
  // Written by name (staging_path()) and never appended to: sync what is there.
  if (file_ == nullptr && buffer_.empty() && fs::exists(staging_, ec)) {
    file_ = std::fopen(staging_.c_str(), "rb+");
    if (file_ == nullptr) Fail("cannot reopen the staging file");
  }
  Flush();
  if (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) Fail("cannot write");
  std::FILE* file = file_;
  file_ = nullptr;
  if (std::fclose(file) != 0) Fail("cannot write");
  fs::rename(staging_, target_, ec);
  if (ec) ThrowIn(AsCommitted(target_), StrCat("cannot move the written file into place: ", ec.message()));
  committed_ = true;
}

void AtomicFile::Fail(std::string_view what) const {
  const int error = errno;  // before anything else can change it
  // The staging file is ours, not the user's: the message names the target, as it will
  // be once its directory is committed.
  ThrowIn(AsCommitted(target_), StrCat(what, ": ", std::strerror(error)));
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  AtomicFile file(path);
  file.Append(bytes);
  file.Commit();
}

std::string ReadWholeFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowIn(path, "file not found");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) ThrowIn(path, StrCat("cannot get the file size: ", ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowIn(path, "cannot open for reading");
  std::string data(static_cast<size_t>(size), '\0');
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in) ThrowIn(path, "read failed");
  return data;
}

}  // namespace ulr
