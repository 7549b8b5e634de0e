#include "pipeline/progress.h"

#include "pipeline/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace ulr {
namespace {

std::atomic<bool> g_quiet{false};

std::string FormatDuration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  return buffer;
}

}  // namespace

void Progress::SetQuiet(bool quiet) { g_quiet = quiet; }
bool Progress::Quiet() { return g_quiet; }

Progress::Progress(std::string stage, size_t total)
    : stage_(std::move(stage)),
      total_(total),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (done_ < total_) Print(true);  // interrupted by an error: still end the line
}

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::Advance(size_t count) {
  ThrowIfInterrupted();  // long work advances a bar: the place a signal stops it
  done_ += count;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const bool final = done_ >= total_;
  if (final || since >= (terminal_ ? 0.2 : 5.0)) {
    last_print_ = now;
    Print(final);
  }
}

void Progress::Print(bool final) {
  if (g_quiet) return;
  const double elapsed = ElapsedSeconds();
  const double fraction = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  std::string line = stage_ + ": " + std::to_string(done_) + "/" + std::to_string(total_) + " (" +
                     std::to_string(static_cast<int>(100.0 * fraction)) + "%)";
  if (final) {
    line += " in " + FormatDuration(elapsed);
  } else if (done_ > 0) {
    line += " ETA " + FormatDuration(elapsed * (1.0 - fraction) / fraction);
  }
  std::fprintf(stderr, terminal_ ? "\r%-70s%s" : "%s%s", line.c_str(),
               (final || !terminal_) ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace ulr
