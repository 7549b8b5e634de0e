#include "io/core/atomic_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <cerrno>
#include <cstring>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/paths.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

constexpr char kManifest[] = ".ulr-output.json";

std::string StagingPrefix(const fs::path& destination) {
  return StrCat(".", destination.filename().string(), ".partial-");
}

bool ProcessIsAlive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

fs::path Normalized(fs::path path) {
  // "out/" has an empty filename; the staging name needs the last real component.
  path = path.lexically_normal();
  if (!path.has_filename()) path = path.parent_path();
  if (path.is_relative()) path = fs::absolute(path);
  return path;
}

// The live staging directories and their destinations, for AsCommitted.
std::mutex& StagingMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<fs::path, fs::path>& LiveStagings() {
  static std::map<fs::path, fs::path> stagings;
  return stagings;
}

void Forget(const fs::path& staging) {
  const std::lock_guard<std::mutex> lock(StagingMutex());
  LiveStagings().erase(staging);
}

// What an earlier commit wrote into `directory`, from its manifest.
std::set<std::string> ManifestOf(const fs::path& directory) {
  const fs::path file = directory / kManifest;
  std::ifstream in(file);
  const nlohmann::json manifest = in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
  if (!manifest.is_object() || !manifest.contains("files") || !manifest["files"].is_array()) {
    ThrowIn(directory, StrCat("has no readable ", kManifest, " (the list of what ulr wrote there), so nothing says "
                              "all of it is ulr's; refusing to replace it even with --force (an output of an older "
                              "ulr: delete it yourself)"));
  }
  std::set<std::string> files;
  for (const nlohmann::json& f : manifest["files"]) {
    if (f.is_string()) files.insert(f.get<std::string>());
  }
  return files;
}

// Lists every file under `staging` in its manifest; errors name `destination`.
void WriteManifest(const fs::path& staging, const fs::path& destination) {
  nlohmann::json files = nlohmann::json::array();
  std::error_code ec;
  std::vector<std::string> names;
  for (fs::recursive_directory_iterator it(staging, ec), end; it != end && !ec; it.increment(ec)) {
    if (it->is_regular_file(ec)) names.push_back(it->path().lexically_relative(staging).generic_string());
  }
  if (ec) ThrowIn(destination, StrCat("cannot list what was written: ", ec.message()));
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) files.push_back(n);
  const nlohmann::json manifest = {{"format", "ulr-output"}, {"version", 1}, {"files", files}};
  WriteFileAtomically(staging / kManifest, manifest.dump(1) + "\n");
}

}  // namespace

fs::path AsCommitted(const fs::path& path) {
  const fs::path absolute = path.is_absolute() ? path.lexically_normal() : fs::absolute(path).lexically_normal();
  const std::lock_guard<std::mutex> lock(StagingMutex());
  for (const auto& [staging, destination] : LiveStagings()) {
    if (IsLexicallyInside(absolute, staging)) return destination / absolute.lexically_relative(staging);
  }
  return path;
}

AtomicDirectory::AtomicDirectory(fs::path destination, AtomicDirectoryOptions options)
    : destination_(Normalized(std::move(destination))), options_(std::move(options)) {
  CheckDestination();
  std::error_code ec;
  fs::create_directories(destination_.parent_path(), ec);
  if (ec) ThrowIn(destination_.parent_path(), StrCat("cannot create directory: ", ec.message()));
  RemoveStaleStagingDirectories();

  static std::atomic<int> counter{0};
  staging_ = destination_.parent_path() /
             StrCat(StagingPrefix(destination_), ::getpid(), "-", counter++);
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    ThrowIn(staging_, StrCat("cannot create staging directory: ", ec.message()));
  }
  const std::lock_guard<std::mutex> lock(StagingMutex());
  LiveStagings()[staging_] = destination_;
}

AtomicDirectory::~AtomicDirectory() {
  Forget(staging_);
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void AtomicDirectory::CheckDestination() const {
  std::error_code ec;
  if (!fs::exists(destination_, ec)) return;
  if (!options_.force) {
    ThrowIn(destination_, "already exists; pass --force to replace it");
  }
  if (!fs::is_directory(destination_, ec) || fs::is_symlink(destination_, ec)) {
    ThrowIn(destination_, "exists and is not a directory; refusing to replace it");
  }
  if (fs::is_empty(destination_, ec)) return;
  const bool marked = std::any_of(options_.replaceable_if_contains.begin(), options_.replaceable_if_contains.end(),
                                  [&](const std::string& marker) { return fs::exists(destination_ / marker, ec); });
  if (!marked) {
    ThrowIn(destination_,
            "exists and does not look like an output of this command; refusing to replace it "
            "even with --force");
  }
  // The marker's name is not enough: a folder of the user's may hold a render.json.
  // Only what the manifest of an earlier commit lists may be replaced.
  const std::set<std::string> written = ManifestOf(destination_);
  for (fs::recursive_directory_iterator it(destination_, ec), end; it != end && !ec; it.increment(ec)) {
    const std::string relative = it->path().lexically_relative(destination_).generic_string();
    if (relative == kManifest || it->is_directory(ec)) continue;
    if (!written.count(relative)) {
      ThrowIn(destination_, StrCat("holds ", relative, ", which ulr did not write there; refusing to replace it even "
                                   "with --force (move it out first)"));
    }
  }
}

void AtomicDirectory::RemoveStaleStagingDirectories() const {
  const std::string prefix = StagingPrefix(destination_);
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(destination_.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    // A live owner (this process included) may still be writing; only orphans go.
    if (pid == ::getpid() || ProcessIsAlive(pid)) continue;
    std::error_code ignored;
    fs::remove_all(entry.path(), ignored);
  }
}

void AtomicDirectory::Commit() {
  if (committed_) throw Error(StrCat(destination_.string(), ": committed twice"));
  WriteManifest(staging_, destination_);
  Forget(staging_);  // errors from here on name the destination itself
  std::error_code ec;
  if (!fs::exists(destination_, ec)) {
    // rename(2) fails with EEXIST/ENOTEMPTY if someone created the destination meanwhile:
    // we never clobber a directory we did not check.
    if (::rename(staging_.c_str(), destination_.c_str()) != 0) {
      ThrowIn(destination_, StrCat("cannot move output into place: ", std::strerror(errno)));
    }
    committed_ = true;
    return;
  }
  CheckDestination();
  // Swap atomically: at every instant the destination holds either the old or the
  // new tree. The old one ends up at the staging path and is removed.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, destination_.c_str(), RENAME_EXCHANGE) !=
      0) {
    ThrowIn(destination_, StrCat("cannot replace the existing output: ", std::strerror(errno)));
  }
  committed_ = true;
  fs::remove_all(staging_, ec);
}

}  // namespace ulr
