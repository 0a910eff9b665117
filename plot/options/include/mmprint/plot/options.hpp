// What `mmprint plot` asks mmprint-plot to draw: read from the command line by mmprint (host/),
// which links no drawing library, and drawn by mmprint-plot (plot/). Header-only, as the
// target mmprint::plot_options.
#pragma once

#include <string>

namespace mmprint::plot {

struct Options {
  std::string csv;                  // trajectory CSV or a print's log (a file: it is read twice)
  std::string output;               // OUT.png or OUT.svg; the extension chooses the format
  std::string config;               // --config (empty: built-in defaults), for the limits
  std::string truth;                // --truth: the truth log beside a print's log, or empty
  int width = 1600, height = 1200;  // [px]
};

// The sizes the layout holds together at [px]: `mmprint plot --size` refuses others.
inline constexpr int kMinWidth = 640, kMinHeight = 480, kMaxSize = 8000;

}  // namespace mmprint::plot
