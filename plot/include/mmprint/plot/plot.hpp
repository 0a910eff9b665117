// `mmprint plot`: one picture of a trajectory CSV (as `mmprint dry-run` writes it) to look at
// before trusting the robot with a print: the top view of the nozzle and platform paths, the
// arm's joint positions and the five quasi-velocities over time, against the configured
// limits. Given a print's log (`mmprint print --log`), and optionally the simulator's truth
// log, it draws how the robot followed its plan instead: the thesis' figures 7–14.
//
// Drawn in mmprint-plot alone (main.cpp), which mmprint runs once it has read the command line
// (host/src/plot_launcher.cpp): no other command loads the drawing libraries.
#pragma once

#include "mmprint/core/exit_code.hpp"
#include "mmprint/plot/options.hpp"

namespace mmprint::plot {

// Reads the CSV in constant memory (two passes) and writes the image atomically; reports on
// standard output, and each error in one message on standard error. Returns an ExitCode
// (core/exit_code.hpp).
int run_plot(const Options& options);

}  // namespace mmprint::plot
