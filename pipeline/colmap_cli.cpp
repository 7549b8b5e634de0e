#include "pipeline/colmap_cli.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/error.h"

extern char** environ;

namespace ulr {
namespace fs = std::filesystem;
namespace {

fs::path FindInPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

// Spawns argv with stdout/stderr to `log` (appended); returns the wait status.
int Spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw Error(StrCat("cannot start ", argv[0], ": ", std::strerror(error)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

std::string Tail(const fs::path& file, size_t lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& l : last) out += "\n    " + l;
  return out;
}

}  // namespace

ColmapInstallation FindColmap() {
  ColmapInstallation c;
  const char* override_path = std::getenv("ULR_COLMAP");
  c.executable = override_path && *override_path ? fs::path(override_path) : FindInPath("colmap");
  if (c.executable.empty() || ::access(c.executable.c_str(), X_OK) != 0) {
    throw Error("colmap not found on PATH: install Debian's package `colmap` (scripts/setup does), "
                "or set ULR_COLMAP to its path");
  }
  const fs::path log = fs::temp_directory_path() / StrCat("ulr-colmap-help-", ::getpid(), ".log");
  fs::remove(log);
  Spawn({c.executable.string(), "-h"}, log);
  std::ifstream in(log);
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  in.close();
  fs::remove(log);
  c.banner = first + " " + second;
  std::smatch m;
  if (!std::regex_search(c.banner, m, std::regex(R"(COLMAP\s+([0-9]+\.[0-9]+(\.[0-9]+)?))"))) {
    throw Error(StrCat(c.executable.string(), " does not look like COLMAP: '", c.banner, "'"));
  }
  c.version = m[1];
  c.cuda = c.banner.find("with CUDA") != std::string::npos;
  return c;
}

void RunColmap(const ColmapInstallation& colmap, const std::string& command,
               const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {colmap.executable.string(), command};
  argv.insert(argv.end(), args.begin(), args.end());
  {
    std::ofstream header(log, std::ios::app);
    header << "\n$";
    for (const std::string& a : argv) header << " " << a;
    header << "\n";
  }
  const int status = Spawn(argv, log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(StrCat("colmap ", command, " failed (",
                       WIFEXITED(status) ? StrCat("exit status ", WEXITSTATUS(status)) : std::string("killed"),
                       "); log ", log.string(), ":", Tail(log, 8)));
  }
}

}  // namespace ulr
