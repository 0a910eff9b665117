// The figure of a print's log (`mmprint print --log`, with its `--truth-log` on the
// simulator): the thesis' figures 7–14. See print_figure.cpp.
#pragma once

#include <string>

#include "mmprint/plot/canvas.hpp"

namespace mmprint::plot {

struct PrintFigureInput {
  std::string log;     // the host's log
  std::string truth;   // the simulator's truth log, or empty
  std::string output;  // the image's name, for the report
};

// Whether the CSV at `csv` is a print's log (it has the desired pose, x_qd …).
bool is_print_log(const std::string& csv);

// Reads the logs (twice), draws the figure on `c`, finishes it and prints the errors' RMS
// and maximum. Throws InputError for bad or mismatched logs, Stopped on a stop signal.
void draw_print_figure(const PrintFigureInput& in, Canvas& c);

}  // namespace mmprint::plot
