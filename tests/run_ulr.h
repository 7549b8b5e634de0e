// Running the `ulr` executable as a user would, and checking what it left on disk.
// For the end-to-end tests (tests/*_test.cpp linked into ulr_cli_test).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "tests/text_files.h"

namespace ulr::testkit {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

// Runs `ulr ARGS` with DISPLAY unset: everything but `ulr view` must work headless.
// `env` adds variables (NAME=value ...).
// `shell`: commands the shell runs first (a file-size limit).
inline CommandResult Ulr(const std::string& args, const std::string& env = "", const std::string& shell = "") {
  const std::string command = shell + "env -u DISPLAY -u WAYLAND_DISPLAY " + env + " " + std::string(ULR_EXECUTABLE) +
                              " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// Every entry under `folder`, each file with its bytes and each sub-folder as
// "<folder>": a tree to compare before and after (an empty folder left behind counts).
inline std::map<std::filesystem::path, std::string> TreeUnder(const std::filesystem::path& folder) {
  std::map<std::filesystem::path, std::string> tree;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    tree[std::filesystem::relative(entry.path(), folder)] = entry.is_regular_file() ? ReadText(entry.path()) : "<folder>";
  }
  return tree;
}

// A failed command leaves neither its output nor a half-made one (a staging folder) behind.
inline void ExpectNothingWritten(const std::filesystem::path& out) {
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
  for (const auto& entry : std::filesystem::directory_iterator(out.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
  }
}

}  // namespace ulr::testkit
