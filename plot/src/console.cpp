#include "mmprint/plot/console.hpp"

#include <csignal>

#include "mmprint/core/stop.hpp"

namespace mmprint::plot {

namespace {
extern "C" void on_interrupt(int) { request_stop(); }
}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR2, SIGALRM, SIGXCPU, SIGXFSZ})
    sigaction(s, &sa, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, nullptr);
}

bool interrupted() { return stop_requested(); }

}  // namespace mmprint::plot
