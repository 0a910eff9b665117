// The process's request to stop: set by a signal (Ctrl-C, SIGTERM, the terminal gone), looked
// at by every long loop between its steps and by every blocking wait when the signal wakes it
// (a read on a stalled pipe returns EINTR), so that no wait outlasts the request.
#pragma once

#include <exception>

namespace mmprint {

// Installs the process's stop signals: SIGINT, SIGTERM, SIGHUP (the terminal gone), SIGQUIT,
// SIGUSR2, SIGALRM, SIGXCPU and SIGXFSZ — every signal that would end the process and can be
// caught — request a stop (without SA_RESTART, so a blocking read returns EINTR), and SIGPIPE
// is ignored (a write to a closed pipe fails with EPIPE instead of ending the run mid-write).
void install_stop_signals();

// Async-signal-safe: what a signal handler calls.
void request_stop() noexcept;
bool stop_requested() noexcept;
// For tests, and for a process that goes on after handling a stop (none does today).
void clear_stop_request() noexcept;

// Thrown by a wait that a stop request ended (the line reader's read, for one): the command
// catches it and ends as interrupted (exit 130), its outputs removed, its motors stopped.
struct Stopped : std::exception {
  const char* what() const noexcept override { return "stopped by a signal"; }
};

}  // namespace mmprint
