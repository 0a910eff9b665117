// `mmprint plot`'s hand-over to mmprint-plot (plot/), which draws what its options ask
// (plot/options/: the one definition both sides read). mmprint itself links no drawing library.
#pragma once

#include <string_view>

#include "mmprint/plot/options.hpp"

namespace mmprint::host {

// `mmprint plot`: replaces the process with mmprint-plot (beside mmprint), which draws the
// figure and returns an ExitCode; returns only if that cannot be run (kExitInternal, with the
// reason on stderr).
int launch_plot(const plot::Options& options);

// Parses "WxH" (e.g. "1600x1200") into width and height within the sizes mmprint-plot accepts
// (plot::kMinWidth…); false, and nothing changed, when it is not that.
bool parse_plot_size(std::string_view text, int& width, int& height);

}  // namespace mmprint::host
