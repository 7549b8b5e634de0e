#include "io/core/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/core/error.h"
#include "tests/file_size_limit.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ulr-atomic-file-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Everything in the directory but `keep`: staging files left behind would show here.
  std::vector<std::string> Others(const std::string& keep) const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (entry.path().filename() != keep) names.push_back(entry.path().filename().string());
    }
    return names;
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesTheWholeFileAndLeavesNothingElse) {
  const std::string big(3 << 20, 'x');  // past the flush size: written in pieces
  WriteFileAtomically(dir_ / "a.json", big);
  EXPECT_EQ(ReadWholeFile(dir_ / "a.json"), big);
  WriteFileAtomically(dir_ / "a.json", "small");  // replaces
  EXPECT_EQ(ReadWholeFile(dir_ / "a.json"), "small");
  EXPECT_EQ(Others("a.json"), std::vector<std::string>{});
}

TEST_F(AtomicFileTest, AFailureBeforeCommitLeavesTheOldFile) {
  WriteFileAtomically(dir_ / "a.txt", "old");
  try {
    AtomicFile file(dir_ / "a.txt");
    file.Append("new, but never committed");
    throw Error("a failure mid-write");
  } catch (const Error&) {
  }
  EXPECT_EQ(ReadWholeFile(dir_ / "a.txt"), "old");
  EXPECT_EQ(Others("a.txt"), std::vector<std::string>{});
}

TEST_F(AtomicFileTest, StagingKeepsTheExtensionForWritersThatChooseByIt) {
  AtomicFile file(dir_ / "frame.png");
  EXPECT_EQ(file.staging_path().extension(), ".png");
  EXPECT_EQ(file.staging_path().parent_path(), dir_);  // same file system: rename is atomic
  std::ofstream(file.staging_path()) << "written by name";
  file.Commit();
  EXPECT_EQ(ReadWholeFile(dir_ / "frame.png"), "written by name");
  EXPECT_EQ(Others("frame.png"), std::vector<std::string>{});
}

// A full disk (tests/file_size_limit.h) fails the write, naming the file.
TEST_F(AtomicFileTest, AFullDiskIsAnErrorNamingTheFileAndKeepsTheOldOne) {
  WriteFileAtomically(dir_ / "model.bin", "old");
  std::string message;
  {
    const testkit::FileSizeLimit limit(64 * 1024);
    try {
      WriteFileAtomically(dir_ / "model.bin", std::string(4 << 20, 'x'));
    } catch (const Error& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find((dir_ / "model.bin").string() + ": cannot write"), std::string::npos) << message;
  EXPECT_EQ(ReadWholeFile(dir_ / "model.bin"), "old");
  EXPECT_EQ(Others("model.bin"), std::vector<std::string>{});
}

TEST_F(AtomicFileTest, ReadingAMissingFileNamesIt) {
  try {
    ReadWholeFile(dir_ / "missing.txt");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.txt: file not found"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ulr
