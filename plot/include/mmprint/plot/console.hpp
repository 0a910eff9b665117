// What the plot shares with the terminal: Ctrl-C (mmprint-plot's own handler: plot may not
// link host, the command line), and the progress line, counts and durations that every command
// writes (core/progress.hpp, core/text.hpp).
#pragma once

#include "mmprint/core/progress.hpp"
#include "mmprint/core/text.hpp"

namespace mmprint::plot {

using mmprint::format_count;
using mmprint::format_duration;
using mmprint::Progress;
using mmprint::stderr_is_terminal;

// Installs the handler that sets interrupted() on SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR2,
// SIGALRM, SIGXCPU and SIGXFSZ, and ignores SIGPIPE (mmprint-plot's main does).
void install_interrupt_handler();
// Set by those signals: a pass stops at its next look and no output is written.
bool interrupted();

}  // namespace mmprint::plot
