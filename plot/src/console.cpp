#include "mmprint/plot/console.hpp"

#include "mmprint/core/stop.hpp"

namespace mmprint::plot {

void install_interrupt_handler() { install_stop_signals(); }

bool interrupted() { return stop_requested(); }

}  // namespace mmprint::plot
