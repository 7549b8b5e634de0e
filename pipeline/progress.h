// Progress of long work on stderr: stage, count, percentage, ETA.
//
// On a terminal the line redraws in place; otherwise (logs, CI) a line is printed at
// most every few seconds, and always for the last item.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace ulr {

class Progress {
 public:
  Progress(std::string stage, size_t total);
  ~Progress();  // finishes the line, with the elapsed time
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(size_t count = 1);
  double ElapsedSeconds() const;

  // Silences every Progress (tests, --quiet).
  static void SetQuiet(bool quiet);
  static bool Quiet();

 private:
  void Print(bool final);

  std::string stage_;
  size_t total_;
  size_t done_ = 0;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace ulr
