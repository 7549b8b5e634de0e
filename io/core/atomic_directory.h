// An output directory that appears whole or not at all.
//
// Everything is written into a hidden staging directory next to the destination
// (".NAME.partial-PID-N"); Commit() renames it into place, atomically swapping with
// an existing destination when replacing one. A process killed mid-write leaves only
// the hidden staging directory, which the next writer to the same destination
// removes once its owning process is gone.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ulr {

struct AtomicDirectoryOptions {
  // Replace an existing destination. Without it an existing destination is an error.
  bool force = false;
  // With `force`, an existing destination is replaced only if it is empty, or holds one
  // of these files and nothing but what an earlier commit wrote there (the manifest,
  // .ulr-output.json, that Commit writes lists it): a guard against `--force` pointed
  // at the wrong folder, or at an output the user has since put files into.
  std::vector<std::string> replaceable_if_contains;
};

class AtomicDirectory {
 public:
  // Throws ulr::Error if the destination exists (and may not be replaced), or if the
  // staging directory cannot be created.
  AtomicDirectory(std::filesystem::path destination, AtomicDirectoryOptions options);
  ~AtomicDirectory();  // removes the staging directory unless committed
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  // Where to write the contents.
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& destination() const { return destination_; }

  // Lists what the staging directory holds in its manifest, then moves it into place.
  // After this, staging() is gone.
  void Commit();

 private:
  void CheckDestination() const;
  void RemoveStaleStagingDirectories() const;

  std::filesystem::path destination_;
  std::filesystem::path staging_;
  AtomicDirectoryOptions options_;
  bool committed_ = false;
};

// `path` as it will be once its directory is committed, where it lies inside a live
// AtomicDirectory's staging directory; other paths as they are. Errors name what the
// user asked for (OUT/frame_000.png), not the hidden staging path.
std::filesystem::path AsCommitted(const std::filesystem::path& path);

}  // namespace ulr
