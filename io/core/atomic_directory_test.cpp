#include "io/core/atomic_directory.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "tests/file_size_limit.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::TempDir;

void Touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

using testkit::ReadText;

int CountStaging(const fs::path& parent) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(parent)) {
    if (e.path().filename().string().find(".partial-") != std::string::npos) ++n;
  }
  return n;
}

TEST(AtomicDirectory, AppearsOnlyOnCommit) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  {
    AtomicDirectory dir(out, {});
    Touch(dir.staging() / "bundle.json");
    EXPECT_FALSE(fs::exists(out));
    dir.Commit();
  }
  EXPECT_TRUE(fs::exists(out / "bundle.json"));
  EXPECT_EQ(CountStaging(tmp.path()), 0);
}

TEST(AtomicDirectory, RefusesExistingWithoutForce) {
  TempDir tmp;
  fs::create_directories(tmp / "out");
  Touch(tmp / "out/bundle.json", "old");
  try {
    AtomicDirectory dir(tmp / "out", {});
    FAIL() << "an existing output was accepted without force";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already exists; pass --force"), std::string::npos);
  }
  EXPECT_EQ(ReadText(tmp / "out/bundle.json"), "old");
}

// An earlier output: written through an AtomicDirectory, so its manifest lists it.
void WriteOutput(const fs::path& out, const std::vector<std::pair<std::string, std::string>>& files) {
  AtomicDirectory dir(out, {true, {"bundle.json"}});
  for (const auto& [name, text] : files) {
    fs::create_directories((dir.staging() / name).parent_path());
    Touch(dir.staging() / name, text);
  }
  dir.Commit();
}

TEST(AtomicDirectory, ForceReplacesAnOutputAtomically) {
  TempDir tmp;
  WriteOutput(tmp / "out", {{"bundle.json", "old"}, {"stale.txt", "x"}, {"images/v0.png", "x"}});
  EXPECT_TRUE(fs::exists(tmp / "out/.ulr-output.json"));
  AtomicDirectory dir(tmp / "out", {true, {"bundle.json"}});
  Touch(dir.staging() / "bundle.json", "new");
  EXPECT_EQ(ReadText(tmp / "out/bundle.json"), "old");  // untouched until commit
  dir.Commit();
  EXPECT_EQ(ReadText(tmp / "out/bundle.json"), "new");
  EXPECT_FALSE(fs::exists(tmp / "out/stale.txt"));
  EXPECT_EQ(CountStaging(tmp.path()), 0);
}

TEST(AtomicDirectory, ForceNeverReplacesAForeignDirectory) {
  TempDir tmp;
  fs::create_directories(tmp / "photos");
  Touch(tmp / "photos/IMG_0001.JPG");
  EXPECT_THROW(AtomicDirectory(tmp / "photos", {true, {"bundle.json"}}), Error);
  EXPECT_TRUE(fs::exists(tmp / "photos/IMG_0001.JPG"));
  Touch(tmp / "file");
  EXPECT_THROW(AtomicDirectory(tmp / "file", {true, {"bundle.json"}}), Error);
}

// The marker's name is not enough: a user's folder that happens to hold a render.json,
// or an earlier output the user has since put a file into, is not replaced.
TEST(AtomicDirectory, ForceReplacesOnlyWhatAnEarlierCommitWrote) {
  TempDir tmp;
  const auto refused = [&](const fs::path& out) {
    try {
      AtomicDirectory(out, {true, {"bundle.json"}});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  fs::create_directories(tmp / "notes");
  Touch(tmp / "notes/bundle.json", "mine");
  Touch(tmp / "notes/letter.txt", "precious");
  EXPECT_NE(refused(tmp / "notes").find("has no readable .ulr-output.json"), std::string::npos) << refused(tmp / "notes");
  WriteOutput(tmp / "out", {{"bundle.json", "b"}, {"images/v0.png", "x"}});
  EXPECT_EQ(refused(tmp / "out"), "");
  Touch(tmp / "out/images/mine.jpg", "precious");
  EXPECT_NE(refused(tmp / "out").find("holds images/mine.jpg, which ulr did not write there"), std::string::npos)
      << refused(tmp / "out");
  EXPECT_EQ(ReadText(tmp / "notes/letter.txt"), "precious");
  EXPECT_EQ(ReadText(tmp / "out/images/mine.jpg"), "precious");
  // Once the user's file is gone, the output is replaceable again.
  fs::remove(tmp / "out/images/mine.jpg");
  EXPECT_EQ(refused(tmp / "out"), "");
}

TEST(AtomicDirectory, FailureBeforeCommitLeavesNothing) {
  TempDir tmp;
  try {
    AtomicDirectory dir(tmp / "out", {});
    Touch(dir.staging() / "half-written");
    throw Error("simulated failure while writing");
  } catch (const Error&) {
  }
  EXPECT_FALSE(fs::exists(tmp / "out"));
  EXPECT_EQ(CountStaging(tmp.path()), 0);
}

// A write that fails inside the staging directory (here a full disk) names the file the
// user asked for, not the hidden staging path; committed, paths are themselves again.
TEST(AtomicDirectory, ErrorsNameTheDestinationNotTheStaging) {
  TempDir tmp;
  std::string message;
  {
    AtomicDirectory out(tmp / "frames", {});
    EXPECT_EQ(AsCommitted(out.staging() / "sub/frame_000.png"), out.destination() / "sub/frame_000.png");
    try {
      const testkit::FileSizeLimit full(64);
      WriteFileAtomically(out.staging() / "frame_000.png", std::string(4096, 'x'));
    } catch (const Error& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find((tmp / "frames/frame_000.png").string() + ": cannot write: File too large"), std::string::npos)
      << message;
  EXPECT_EQ(message.find(".partial"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(tmp / "frames"));
  // Once the directory is gone (or committed), its staging path means nothing more.
  const fs::path elsewhere = tmp / ".frames.partial-1-0/x.png";
  EXPECT_EQ(AsCommitted(elsewhere), elsewhere);
}

TEST(AtomicDirectory, KilledWriterLeavesNoPartialOutputAndIsCleanedUp) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child writes part of an output and is killed mid-write: no destructor runs.
    AtomicDirectory dir(out, {});
    Touch(dir.staging() / "bundle.json", "{ \"views\": [");
    ::raise(SIGKILL);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(out)) << "a killed writer left a partial output";
  EXPECT_EQ(CountStaging(tmp.path()), 1);  // its hidden staging directory
  {
    AtomicDirectory next(out, {});  // the next writer removes the orphan
    EXPECT_EQ(CountStaging(tmp.path()), 1);  // only its own
    next.Commit();
  }
  EXPECT_EQ(CountStaging(tmp.path()), 0);
  EXPECT_TRUE(fs::is_directory(out));
}

TEST(AtomicDirectory, TrailingSlashNamesTheSameDirectory) {
  TempDir tmp;
  AtomicDirectory dir(tmp.path().string() + "/out/", {});
  dir.Commit();
  EXPECT_TRUE(fs::is_directory(tmp / "out"));
}

}  // namespace
}  // namespace ulr
