// The figure of a trajectory CSV (`mmprint dry-run`): the top view of the nozzle and platform
// paths, and the joints and velocities over time against their limits. See
// trajectory_figure.cpp.
#pragma once

#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/plot/canvas.hpp"

namespace mmprint::plot {

struct TrajectoryFigureInput {
  std::string csv;          // the trajectory CSV
  JointLimits limits;       // drawn beside each series, and what exceeds them is reported
  std::string config_name;  // where the limits come from, for the figure
  std::string output;       // the image's name, for the report
};

// Reads the CSV (twice), draws the figure on `c`, finishes it and reports on standard output
// what exceeds a limit. Throws InputError for a bad CSV, Stopped on a stop signal.
void draw_trajectory_figure(const TrajectoryFigureInput& in, Canvas& c);

}  // namespace mmprint::plot
