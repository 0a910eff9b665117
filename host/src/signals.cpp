#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <memory>
#include <utility>

#include "console.hpp"
#include "mmprint/core/stop.hpp"

namespace mmprint::host {

namespace {
volatile std::sig_atomic_t g_usr1_requests = 0;
extern "C" void on_usr1(int) { g_usr1_requests = g_usr1_requests + 1; }
}  // namespace

bool interrupted() { return stop_requested(); }

int take_usr1_requests() {
  const int n = g_usr1_requests;
  g_usr1_requests = 0;
  return n;
}

void install_signal_handlers() {
  // Every signal that would end the process by default and can be caught ends the run as
  // Ctrl-C does: the motors stopped, the outputs removed, the logs written (core/stop.hpp).
  install_stop_signals();
  struct sigaction pause {};
  pause.sa_handler = on_usr1;
  sigemptyset(&pause.sa_mask);
  sigaction(SIGUSR1, &pause, nullptr);
}

TerminalKeys::TerminalKeys(bool wanted) {
  if (!wanted || !::isatty(STDIN_FILENO) || ::tcgetattr(STDIN_FILENO, &saved_) != 0) return;
  termios t = saved_;
  t.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  active_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &t) == 0;
}

TerminalKeys::~TerminalKeys() {
  if (active_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
}

int TerminalKeys::poll() {
  if (!active_) return -1;
  unsigned char c = 0;
  return ::read(STDIN_FILENO, &c, 1) == 1 ? c : -1;
}

runtime::Operator terminal_operator(TerminalKeys* keys) {
  // The keys are read once a period: a pause and an emergency stop pressed together both
  // count. The key `x` is remembered until asked for.
  struct Keys {
    TerminalKeys* terminal;
    int toggles = 0;
    bool stop = false;
    void read() {
      if (!terminal) return;
      for (int c; (c = terminal->poll()) >= 0;) {
        if (c == 'p' || c == 'P' || c == ' ') ++toggles;
        if (c == 'x' || c == 'X') stop = true;
      }
    }
  };
  auto k = std::make_shared<Keys>(Keys{keys});
  runtime::Operator op;
  op.interrupted = [] { return interrupted(); };
  op.pause_toggles = [k] {
    k->read();
    const int n = take_usr1_requests() + k->toggles;
    k->toggles = 0;
    return n;
  };
  op.emergency_stop = [k] {
    k->read();
    return std::exchange(k->stop, false);
  };
  op.attended = [k] { return k->terminal != nullptr && k->terminal->active(); };
  op.note = [](const std::string& m) { fmt::print(stderr, "{}\n", m); };
  return op;
}

}  // namespace mmprint::host
