// SIGINT (Ctrl-C) and SIGTERM (kill, a scheduler's time limit) as a request to stop, for work that would otherwise
// leave a file half-written: while an InterruptScope lives, either signal only sets a flag, which the work polls
// (interruptRequested) and answers by throwing Interrupted; the unwinding removes what it was writing, and the
// program exits with 128 + the signal, as a shell reports a process the signal ended. Outside a scope the signals
// keep their default action; one that came after the work's last poll is raised again when the scope ends. SIGKILL
// cannot be caught: what it leaves the next run removes and names.
#pragma once

#include <stdexcept>
#include <string>

namespace gso {

class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

class InterruptScope {
 public:
  InterruptScope();  // installs the handlers (scopes nest; the outermost restores the previous ones)
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

// The signal that asked to stop within the current scope, or 0.
int interruptRequested();

// Throws Interrupted when a signal asked to stop.
inline void stopIfInterrupted() {
  if (const int s = interruptRequested(); s != 0) throw Interrupted(s);
}

}  // namespace gso
