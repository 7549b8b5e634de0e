// End-to-end runs of the `ulr` executable: exit codes, messages, files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "tests/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using ulr::testing::TempDir;

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

// Runs `ulr ARGS` with DISPLAY unset: everything but `ulr view` must work headless.
CommandResult Ulr(const std::string& args) {
  const std::string command = "env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(ULR_EXECUTABLE) +
                              " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST(Cli, HelpExplainsEveryCommandAndOption) {
  const CommandResult help = Ulr("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"synth", "info", "preview"}) {
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  }
  const CommandResult synth = Ulr("synth --help");
  EXPECT_EQ(synth.exit_code, 0);
  for (const char* option : {"--preset", "--object", "--mode", "--seed", "--distortion", "--noise",
                             "--exposure-jitter", "--background", "--supersampling", "--force"}) {
    EXPECT_NE(synth.output.find(option), std::string::npos) << option;
  }
}

TEST(Cli, UsageErrorsExitNonZero) {
  EXPECT_EQ(Ulr("").exit_code, 106);  // CLI11: a subcommand is required
  EXPECT_NE(Ulr("synth").exit_code, 0);
  const CommandResult bad = Ulr("synth /tmp/never --preset huge");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("unknown capture preset 'huge'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists("/tmp/never"));
}

TEST(Cli, SynthInfoPreviewChainHeadless) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  const CommandResult synth = Ulr("synth " + scene + " --preset tiny --test-views 1");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  EXPECT_NE(synth.output.find("EGL"), std::string::npos);
  EXPECT_NE(synth.output.find("synth: photos: 9/9"), std::string::npos) << synth.output;

  const CommandResult info = Ulr("info " + scene + "/bundle");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("9 in the blend set, 1 held out"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("2048 px"), std::string::npos);

  const CommandResult info_json = Ulr("info --json " + scene + "/bundle");
  EXPECT_EQ(info_json.exit_code, 0);
  EXPECT_NE(info_json.output.find("\"gpu_memory\""), std::string::npos);

  const std::string frames = (tmp / "frames").string();
  const CommandResult preview = Ulr("-q preview " + scene + "/bundle " + frames + " --frames 3 --width 64 --height 48");
  ASSERT_EQ(preview.exit_code, 0) << preview.output;
  EXPECT_TRUE(fs::exists(tmp / "frames/frame_002.png"));
  EXPECT_TRUE(fs::exists(tmp / "frames/preview.json"));
}

TEST(Cli, NeverOverwritesWithoutForce) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0").exit_code, 0);
  const auto before = fs::last_write_time(tmp / "scene/scene.json");
  const CommandResult again = Ulr("-q synth " + scene + " --preset tiny --test-views 0");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("already exists; pass --force"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(tmp / "scene/scene.json"), before);
  EXPECT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0 --force").exit_code, 0);

  // --force is not a licence to delete a folder that ulr did not write.
  fs::create_directories(tmp / "holiday");
  std::ofstream(tmp / "holiday/IMG_0001.JPG") << "precious";
  const CommandResult foreign = Ulr("-q synth " + (tmp / "holiday").string() + " --preset tiny --force");
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_TRUE(fs::exists(tmp / "holiday/IMG_0001.JPG"));
}

TEST(Cli, InfoRejectsABrokenBundleNamingFileAndField) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0").exit_code, 0);
  fs::remove(tmp / "scene/bundle/images/photo_004.png");
  const CommandResult info = Ulr("info " + scene + "/bundle");
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.output.find("bundle.json: views[4].image: missing file"), std::string::npos)
      << info.output;
  const CommandResult none = Ulr("info " + (tmp / "nothing").string());
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.output.find("nothing"), std::string::npos);
}

}  // namespace
