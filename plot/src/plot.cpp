// mmprint plot: the options checked, then the figure the CSV asks for (a print's log, or a
// trajectory), and every error turned into its one message and exit code.
#include "mmprint/plot/plot.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <optional>
#include <string>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/stop.hpp"
#include "mmprint/plot/canvas.hpp"
#include "mmprint/plot/kit.hpp"
#include "mmprint/plot/print_figure.hpp"
#include "mmprint/plot/trajectory_figure.hpp"

namespace mmprint::plot {

int run_plot(const Options& o) {
  const std::optional<Format> format = format_of(o.output);
  if (!format) {
    fmt::print(stderr, "{}: error: unknown image format: the output must end in .png or .svg\n",
               o.output);
    return kExitUsage;
  }
  if (o.width < kMinWidth || o.height < kMinHeight || o.width > kMaxSize || o.height > kMaxSize) {
    fmt::print(stderr, "plot: error: size {}x{} px: must be {}x{} to {}x{}\n", o.width, o.height,
               kMinWidth, kMinHeight, kMaxSize, kMaxSize);
    return kExitUsage;
  }
  if (o.csv == "-") {
    fmt::print(stderr, "plot: error: the CSV is read twice: give a file, not standard input\n");
    return kExitUsage;
  }
  // Each CSV is read twice (its ranges, then its drawing): a FIFO or a device would give
  // nothing the second time, or block on its opening for a writer that has gone.
  for (const std::string& in : {o.csv, o.truth}) {
    std::error_code ec;
    const auto st = std::filesystem::status(in, ec);
    if (in.empty() || ec || !std::filesystem::exists(st)) continue;  // the reader says why
    if (!std::filesystem::is_regular_file(st)) {
      fmt::print(stderr,
                 "{}: error: not a regular file (a FIFO, a device, a directory): the CSV "
                 "is read twice, give a file\n",
                 in);
      return kExitInput;
    }
  }
  std::optional<Config> config;
  try {
    config = o.config.empty() ? default_config() : load_config(o.config);
  } catch (const Error& e) {  // a bad --config: its one message
    fmt::print(stderr, "{}\n", e.what());
    return kExitUsage;
  }
  const bool print_log = is_print_log(o.csv);
  if (!o.truth.empty() && !print_log) {
    fmt::print(stderr,
               "{}: error: --truth goes with a print's log (mmprint print --log), and this is "
               "not one (it has no column 'x_qd')\n",
               o.csv);
    return kExitUsage;
  }

  try {
    // Opened first, so that an output that cannot be written fails before a long read; only
    // renamed into place once the image is complete, so a failure leaves nothing behind.
    AtomicFile out(o.output, {o.csv, o.truth, o.config});
    Canvas canvas(*format, o.width, o.height, out);
    if (print_log) {
      draw_print_figure({o.csv, o.truth, o.output}, canvas);
    } else {
      draw_trajectory_figure(
          {o.csv, config->limits,
           o.config.empty() ? std::string("the built-in configuration") : o.config, o.output},
          canvas);
    }
  } catch (const Stopped&) {  // seen between rows, or a signal woke a read
    fmt::print(stderr, "{}: interrupted; no output written\n", o.csv);
    return kExitInterrupted;
  } catch (const Error& e) {  // bad input, or the output cannot be written
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace mmprint::plot
