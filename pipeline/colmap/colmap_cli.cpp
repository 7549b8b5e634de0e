#include "pipeline/colmap/colmap_cli.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/core/error.h"
#include "pipeline/interrupt.h"
#include "pipeline/progress.h"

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

// Spawns argv with stdout/stderr to `log` (appended); returns the wait status. While it
// runs, new log lines go to `progress` (if any) every 200 ms.
int Spawn(const std::vector<std::string>& argv, const fs::path& log, const LogProgress* progress = nullptr) {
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
  const ForwardSignalsTo forward(pid);  // a SIGTERM to ulr ends the child too
  int status = 0;
  if (!progress) {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ThrowIfInterrupted();
    return status;
  }
  Progress bar(progress->stage, progress->total);
  std::ifstream in(log);
  in.seekg(0, std::ios::end);
  size_t done = 0;
  std::string partial;
  const auto read_new_lines = [&] {
    in.clear();
    for (std::string line; std::getline(in, line);) {
      if (in.eof()) {  // no newline yet: keep it for the next round
        partial += line;
        break;
      }
      const size_t now = std::min(progress->total, progress->count(partial + line, done));
      partial.clear();
      if (now > done) bar.Advance(now - done);
      done = std::max(done, now);
    }
  };
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) break;
    read_new_lines();
    ::usleep(200'000);
  }
  ThrowIfInterrupted();  // the child is gone: stop before reading what it left
  read_new_lines();
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && done < progress->total) bar.Advance(progress->total - done);
  return status;
}

// The numbers in "... [a/b] ..." or "... [a/b, c/d] ...".
std::vector<size_t> BracketNumbers(const std::string& line, const std::string& prefix) {
  std::vector<size_t> numbers;
  const size_t at = line.find(prefix);
  if (at == std::string::npos) return numbers;
  const size_t open = line.find('[', at), close = line.find(']', at);
  if (open == std::string::npos || close == std::string::npos) return numbers;
  std::string inside = line.substr(open + 1, close - open - 1);
  for (char& ch : inside) if (!std::isdigit(static_cast<unsigned char>(ch))) ch = ' ';
  std::stringstream s(inside);
  for (size_t v; s >> v;) numbers.push_back(v);
  return numbers;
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
  if (override_path && *override_path) {
    c.executable = override_path;
    std::error_code ec;
    const fs::perms exec = fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec;
    if (!fs::is_regular_file(c.executable, ec) || (fs::status(c.executable, ec).permissions() & exec) == fs::perms::none ||
        ::access(c.executable.c_str(), X_OK) != 0) {
      throw Error(StrCat("ULR_COLMAP=", c.executable.string(), ": ",
                         fs::exists(c.executable, ec) ? "not an executable file" : "no such file",
                         " (unset it to use the colmap on PATH)"));
    }
  } else {
    c.executable = FindInPath("colmap");
    if (c.executable.empty()) {
      throw Error("colmap not found on PATH: install Debian's package `colmap` (scripts/setup does), "
                  "or set ULR_COLMAP to its path");
    }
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

void CheckColmapVersion(const ColmapInstallation& colmap) {
  int major = 0, minor = 0;
  if (std::sscanf(colmap.version.c_str(), "%d.%d", &major, &minor) != 2) {
    throw Error(StrCat(colmap.executable.string(), ": cannot read a version from '", colmap.banner, "'"));
  }
  if (major < 3 || (major == 3 && minor < 8)) {
    throw Error(StrCat(colmap.executable.string(), " is COLMAP ", colmap.version,
                       "; ulr needs 3.8 (Debian 12's package `colmap`) or newer"));
  }
  if (major != 3 || minor != 8) {
    std::fprintf(stderr, "ulr: warning: COLMAP %s: ulr is tested with 3.8; if a command rejects an option, "
                         "its log says which\n", colmap.version.c_str());
  }
}

void RunColmap(const ColmapInstallation& colmap, const std::string& command,
               const std::vector<std::string>& args, const fs::path& log, const LogProgress* progress) {
  std::vector<std::string> argv = {colmap.executable.string(), command};
  argv.insert(argv.end(), args.begin(), args.end());
  {
    // Appended, not replaced: the log keeps every call of the stage (a relaxed retry).
    std::ofstream header(log, std::ios::app);
    header << "\n$";
    for (const std::string& a : argv) header << " " << a;
    header << "\n";
    header.close();
    if (!header) ThrowIn(log, "cannot write the log");
  }
  const int status = Spawn(argv, log, progress);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(StrCat("colmap ", command, " failed (",
                       WIFEXITED(status) ? StrCat("exit status ", WEXITSTATUS(status)) : std::string("killed"),
                       "); log ", log.string(), ":", Tail(log, 8)));
  }
}

LogProgress FeatureExtractionProgress(size_t photos) {
  return {"features", photos, [](const std::string& line, size_t done) {
            const std::vector<size_t> n = BracketNumbers(line, "Processed file");
            return n.size() == 2 ? std::max(done, n[0]) : done;
          }};
}

LogProgress MatchingProgress(const std::string& stage, size_t blocks) {
  return {stage, blocks, [](const std::string& line, size_t done) {
            // exhaustive: "Matching block [i/n, j/n]" (row-major over n x n blocks);
            // sequential and vocabulary tree: "Matching image [i/n]".
            std::vector<size_t> n = BracketNumbers(line, "Matching block");
            if (n.size() == 4) return std::max(done, (n[0] - 1) * n[3] + n[2]);
            n = BracketNumbers(line, "Matching image");
            return n.size() == 2 ? std::max(done, n[0]) : done;
          }};
}

LogProgress MappingProgress(size_t photos) {
  return {"mapping (registered photos)", photos, [](const std::string& line, size_t done) {
            const size_t at = line.find("Registering image #");
            if (at == std::string::npos) return done;
            const size_t open = line.find('(', at);
            if (open == std::string::npos) return done;
            return std::max(done, static_cast<size_t>(std::strtoul(line.c_str() + open + 1, nullptr, 10)));
          }};
}

}  // namespace ulr
