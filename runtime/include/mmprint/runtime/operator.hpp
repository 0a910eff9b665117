// What the person at the machine asks of a running command, and what the command tells them:
// polled by the runtime every control period, supplied by the command line (signals, the
// terminal's keys, standard error) — so that nothing below host/ reads a key or prints.
#pragma once

#include <functional>
#include <string>

namespace mmprint::runtime {

struct Operator {
  // Stop now (Ctrl-C, SIGTERM): every motor at once, the run reported as interrupted.
  std::function<bool()> interrupted = [] { return false; };
  // Pause or resume requests since the last call (a key, SIGUSR1): each one toggles.
  std::function<int()> pause_toggles = [] { return 0; };
  // Every motor to stop at once (the operator's emergency key).
  std::function<bool()> emergency_stop = [] { return false; };
  // Someone is there to resume a print that paused on a fault (a terminal's keys); without
  // one, a fault stops the print (exit 4).
  std::function<bool()> attended = [] { return false; };
  // A message for the operator (the link's, as they happen).
  std::function<void(const std::string&)> note = [](const std::string&) {};
};

}  // namespace mmprint::runtime
