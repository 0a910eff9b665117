// `mmprint plot`: one picture of a trajectory CSV (as `mmprint dry-run` writes it) to look at
// before trusting the robot with a print: the top view of the nozzle and platform paths, the
// arm's joint positions and the five quasi-velocities over time, against the configured
// limits. Given a print's log (`mmprint print --log`), and optionally the simulator's truth
// log, it draws how the robot followed its plan instead: the thesis' figures 7–14.
#pragma once

#include <string>
#include <string_view>

namespace mmprint::host {

struct PlotOptions {
  std::string csv;                  // trajectory CSV (a file: it is read twice)
  std::string output;               // OUT.png or OUT.svg; the extension chooses the format
  std::string config;               // --config (empty: built-in defaults), for the limits
  std::string truth;                // --truth: the truth log beside a print's log, or empty
  int width = 1600, height = 1200;  // [px]
};

// Reads the CSV in constant memory (two passes) and writes the image atomically. Returns an
// ExitCode: kExitOk, kExitUsage (bad options or --config), kExitInput (bad CSV, or the output
// cannot be written), kExitInterrupted.
int run_plot(const PlotOptions& options);

// `mmprint plot`: replaces the process with mmprint-plot (beside mmprint), which calls
// run_plot(); returns only if that cannot be run (kExitInternal, with the reason on stderr).
int launch_plot(const PlotOptions& options);

// Parses "WxH" (e.g. "1600x1200") into width and height within the sizes run_plot accepts;
// false, and nothing changed, when it is not that.
bool parse_plot_size(std::string_view text, int& width, int& height);

inline constexpr int kPlotMinWidth = 640, kPlotMinHeight = 480, kPlotMaxSize = 8000;  // [px]

}  // namespace mmprint::host
