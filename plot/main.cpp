// mmprint-plot CSV OUTPUT CONFIG WIDTH HEIGHT TRUTH: the drawing half of `mmprint plot`, run by
// mmprint after it has parsed the command line (host/src/plot_launcher.cpp). CONFIG and TRUTH
// may be "".
#include <fmt/format.h>

#include <cstdlib>
#include <exception>

#include "mmprint/plot/console.hpp"
#include "mmprint/plot/plot.hpp"

int main(int argc, char** argv) {
  using namespace mmprint;
  using namespace mmprint::plot;
  if (argc != 7) {
    fmt::print(stderr, "mmprint-plot is run by `mmprint plot`; see `mmprint plot --help`\n");
    return kExitUsage;
  }
  Options o;
  o.csv = argv[1];
  o.output = argv[2];
  o.config = argv[3];
  o.width = std::atoi(argv[4]);
  o.height = std::atoi(argv[5]);
  o.truth = argv[6];
  install_interrupt_handler();
  try {
    return run_plot(o);
  } catch (const std::exception& e) {
    fmt::print(stderr, "mmprint: internal error: {}\n", e.what());
    return kExitInternal;
  }
}
