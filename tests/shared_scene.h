// Synthetic scenes that several tests read, made once per build rather than once per
// test: ctest runs every test in a process of its own, where a suite's SetUpTestSuite
// would synthesize its scenes again for each test.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "pipeline/progress.h"
#include "pipeline/synth/synth.h"

namespace ulr::testkit {

// An exclusive lock on a file, held for the object's lifetime (flock: released by the
// kernel if the process dies, so a killed test never blocks the next run).
class FileLock {
 public:
  explicit FileLock(const std::filesystem::path& path) : fd_(::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) ThrowIn(path, "cannot lock");
  }
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

// Which build of the test binary is running: the scene options are compiled into it,
// so a scene made by another build may differ.
inline std::string TestBinaryIdentity() {
  struct stat info {};
  if (::stat("/proc/self/exe", &info) != 0) return "unknown";
  return StrCat(std::filesystem::read_symlink("/proc/self/exe").string(), " ", info.st_size, " ",
                info.st_mtim.tv_sec, ".", info.st_mtim.tv_nsec);
}

// The folder `name` under ULR_TEST_SCENE_DIR, made by `make(folder)` once per build of
// the test binary: made again when another build made it (what it holds may differ);
// test processes running at once wait for the first to make it. Tests only read it:
// anything they write goes to a TempDir.
inline std::filesystem::path SharedFolder(const std::string& name,
                                          const std::function<void(const std::filesystem::path&)>& make) {
  namespace fs = std::filesystem;
  const fs::path root = ULR_TEST_SCENE_DIR;
  fs::create_directories(root);
  const fs::path dir = root / name;
  const fs::path stamp = root / (name + ".made-by");
  const std::string identity = TestBinaryIdentity();
  FileLock lock(root / (name + ".lock"));
  std::error_code ec;
  if (fs::exists(stamp, ec) && ReadWholeFile(stamp) == identity && fs::is_directory(dir, ec)) return dir;
  fs::remove(stamp, ec);
  fs::remove_all(dir, ec);  // the harness's own cache (an older build's may predate output manifests)
  make(dir);
  WriteFileAtomically(stamp, identity);
  return dir;
}

// Hands a folder a test made for itself to the later users of SharedFolder(name): copied
// in, unless this build's copy is there already.
inline void ShareFolder(const std::string& name, const std::filesystem::path& made) {
  SharedFolder(name, [&](const std::filesystem::path& dir) {
    std::filesystem::copy(made, dir, std::filesystem::copy_options::recursive);
  });
}

// The scene `name` synthesized with `options` (its output and force are set here).
inline std::filesystem::path SharedScene(const std::string& name, SynthOptions options) {
  Progress::SetQuiet(true);
  return SharedFolder(name, [&](const std::filesystem::path& dir) {
    options.output = dir;
    options.force = false;
    RunSynth(options);
  });
}

// The glossy jug on the paper's five rings (CI steps), 160 px photos without noise: the
// scene the lumigraph, proxy-choice and web tests share (one name, one set of options).
inline SynthOptions DenseJugOptions() {
  SynthOptions dense;
  dense.preset = "ci";
  dense.width = 160;
  dense.supersampling = 2;
  dense.noise = 0.0;
  return dense;
}
inline std::filesystem::path DenseJugScene() { return SharedScene("lumigraph-dense", DenseJugOptions()); }

}  // namespace ulr::testkit
