// SIGINT and SIGTERM end a run cleanly instead of killing it mid-write. The first one is
// noted and passed on to the child process ulr is waiting for (COLMAP); the run stops
// at its next progress step, or once the child has ended, by throwing Interrupted, so
// that every output's staging goes with the unwinding (nothing half-written is left),
// and `ulr` exits with 128 + the signal's number, as a shell reports a killed command.
// A second signal kills at once (its default action), for a run that does not stop.
#pragma once

#include <sys/types.h>

#include "io/core/error.h"

namespace ulr {

class Interrupted : public Error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Once, at the start of main.
void InstallInterruptHandlers();

// Throws Interrupted if a signal arrived.
void ThrowIfInterrupted();

// While it lives, an arriving signal is passed on (as SIGTERM) to `pid`, and a signal
// that arrived before it is passed on at once.
class ForwardSignalsTo {
 public:
  explicit ForwardSignalsTo(pid_t pid);
  ~ForwardSignalsTo();
  ForwardSignalsTo(const ForwardSignalsTo&) = delete;
  ForwardSignalsTo& operator=(const ForwardSignalsTo&) = delete;
};

}  // namespace ulr
