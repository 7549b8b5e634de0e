#include "pipeline/colmap/colmap_cli.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "io/core/error.h"
#include "tests/have_colmap.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

using testkit::HaveColmap;

TEST(ColmapCli, FindsColmapAndReadsItsCapabilities) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  const ColmapInstallation colmap = FindColmap();
  EXPECT_FALSE(colmap.version.empty()) << colmap.banner;
  EXPECT_NE(colmap.banner.find("COLMAP"), std::string::npos);
  // The banner says which build this is; the flag must agree with it.
  EXPECT_EQ(colmap.cuda, colmap.banner.find("with CUDA") != std::string::npos);
}

TEST(ColmapCli, AFailingCommandReportsItsLog) {
  if (!HaveColmap()) GTEST_SKIP() << "colmap is not installed (Debian package colmap)";
  testkit::TempDir tmp;
  const ColmapInstallation colmap = FindColmap();
  const std::filesystem::path log = tmp / "mapper.log";
  try {
    RunColmap(colmap, "mapper",
              {"--database_path", (tmp / "missing.db").string(), "--image_path", tmp.path().string(),
               "--output_path", tmp.path().string()},
              log);
    FAIL() << "mapper on a missing database succeeded";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("colmap mapper failed"), std::string::npos) << message;
    EXPECT_NE(message.find(log.string()), std::string::npos) << message;
  }
  const std::string text = testkit::ReadText(log);
  EXPECT_NE(text.find("$ "), std::string::npos);  // the command line heads its log
}

// A wrong ULR_COLMAP is named as such (not "not found on PATH"); with an empty PATH
// and no ULR_COLMAP, the message says how to install it.
TEST(ColmapCli, MissingExecutableIsAClearError) {
  const auto message = [] {
    try {
      FindColmap();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ::setenv("ULR_COLMAP", "/nonexistent/colmap", 1);
  EXPECT_NE(message().find("ULR_COLMAP=/nonexistent/colmap: no such file"), std::string::npos) << message();
  testkit::TempDir tmp;
  std::ofstream(tmp / "colmap") << "#!/bin/sh\n";
  std::filesystem::permissions(tmp / "colmap", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  ::setenv("ULR_COLMAP", (tmp / "colmap").c_str(), 1);
  EXPECT_NE(message().find("colmap: not an executable file"), std::string::npos) << message();
  ::unsetenv("ULR_COLMAP");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  EXPECT_NE(message().find("install Debian's package `colmap`"), std::string::npos) << message();
  ::setenv("PATH", path.c_str(), 1);
}

}  // namespace
}  // namespace ulr
