#include "core/interrupt.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <exception>

#include <signal.h>

namespace gso {

namespace {

volatile std::sig_atomic_t requested = 0;
std::atomic<int> depth{0};
struct sigaction previous_int, previous_term;

extern "C" void onSignal(int s) { requested = s; }

}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("stopped by ") + (signal == SIGINT    ? "SIGINT"
                                                       : signal == SIGTERM ? "SIGTERM"
                                                                           : "a signal")),
      signal_(signal) {}

InterruptScope::InterruptScope() {
  if (depth++ > 0) return;
  requested = 0;
  struct sigaction a;
  std::memset(&a, 0, sizeof a);
  a.sa_handler = onSignal;
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, &previous_int);
  sigaction(SIGTERM, &a, &previous_term);
  // A signal the process was started ignoring (nohup, a shell's background job) stays ignored.
  if (previous_int.sa_handler == SIG_IGN) sigaction(SIGINT, &previous_int, nullptr);
  if (previous_term.sa_handler == SIG_IGN) sigaction(SIGTERM, &previous_term, nullptr);
}

InterruptScope::~InterruptScope() {
  if (--depth > 0) return;
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  // A signal that came after the work's last poll (while its file was being finished) is not lost: with the
  // handlers restored it is raised again, to end the process as it would have, unless an Interrupted (or another
  // error) is on its way out already and will end it.
  if (const int s = requested; s != 0 && std::uncaught_exceptions() == 0) {
    requested = 0;
    std::raise(s);
  }
}

int interruptRequested() { return requested; }

}  // namespace gso
