// The terminal's side of a run: the signals (Ctrl-C, SIGTERM, SIGUSR1), the operator's keys
// while printing, and the runtime::Operator made of them.
#pragma once

#include <termios.h>

#include "mmprint/runtime/operator.hpp"

namespace mmprint::host {

// Set by SIGINT, SIGTERM, SIGHUP (the terminal gone), SIGQUIT, SIGUSR2, SIGALRM, SIGXCPU and
// SIGXFSZ; long commands poll it and stop cleanly. SIGPIPE is ignored (a write to a closed pipe
// fails with EPIPE instead).
bool interrupted();
// SIGUSR1s since the last call: each toggles a print's pause; in `mmprint sim`, each resets the
// simulated bridge (its reset button).
int take_usr1_requests();
void install_signal_handlers();

// The operator's keys while printing: the terminal in non-canonical mode, no echo, restored
// when done. Nothing if standard input is not a terminal (or carries the G-code).
class TerminalKeys {
 public:
  explicit TerminalKeys(bool wanted);
  ~TerminalKeys();
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;
  bool active() const { return active_; }
  int poll();  // the next key pressed, or −1

 private:
  termios saved_{};
  bool active_ = false;
};

// Ctrl-C stops; SIGUSR1 — and, with `keys`, p or space — pauses and resumes; x stops every
// motor at once; the link's notes go to standard error.
runtime::Operator terminal_operator(TerminalKeys* keys = nullptr);

}  // namespace mmprint::host
