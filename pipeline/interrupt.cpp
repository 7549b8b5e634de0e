#include "pipeline/interrupt.h"

#include <signal.h>

#include "io/core/format.h"

namespace ulr {
namespace {

volatile sig_atomic_t g_signal = 0;  // the first signal that arrived
volatile sig_atomic_t g_child = 0;   // the child to pass it on to, 0: none

// Only async-signal-safe calls: kill, sigaction, raise.
extern "C" void OnInterrupt(int signo) {
  if (g_signal != 0) {
    struct sigaction fallback {};
    fallback.sa_handler = SIG_DFL;
    ::sigaction(signo, &fallback, nullptr);
    ::raise(signo);
    return;
  }
  g_signal = signo;
  const pid_t child = g_child;
  if (child > 0) ::kill(child, SIGTERM);
}

}  // namespace

Interrupted::Interrupted(int signal)
    : Error(StrCat("interrupted by ", signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal",
                   ": stopped; nothing half-written is left")),
      signal_(signal) {}

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  ::sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a wait returns EINTR, and its loop looks again
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void ThrowIfInterrupted() {
  if (const int signal = g_signal; signal != 0) throw Interrupted(signal);
}

ForwardSignalsTo::ForwardSignalsTo(pid_t pid) {
  g_child = pid;
  if (g_signal != 0) ::kill(pid, SIGTERM);  // it arrived while the child was starting
}

ForwardSignalsTo::~ForwardSignalsTo() { g_child = 0; }

}  // namespace ulr
