#include <csignal>

#include "mmprint/host/commands.hpp"

namespace mmprint::host {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
volatile std::sig_atomic_t g_usr1_requests = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }
extern "C" void on_usr1(int) { g_usr1_requests = g_usr1_requests + 1; }
}  // namespace

bool interrupted() { return g_interrupted != 0; }

int take_usr1_requests() {
  const int n = g_usr1_requests;
  g_usr1_requests = 0;
  return n;
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  struct sigaction pause {};
  pause.sa_handler = on_usr1;
  sigemptyset(&pause.sa_mask);
  sigaction(SIGUSR1, &pause, nullptr);
}

}  // namespace mmprint::host
