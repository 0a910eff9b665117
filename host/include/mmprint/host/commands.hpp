// The `mmprint` commands. Each returns the process exit code; only main() exits.
#pragma once

#include <optional>
#include <string>

#include "mmprint/core/config.hpp"

namespace mmprint::host {

// Exit codes shared by every command.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,  // bad command line, or a bad --config file
  kExitInput = 2,  // the G-code (or the file being checked) is bad
  kExitDevice = 3,  // the robot's link failed: the port, the bridge, the line
  kExitInterrupted = 130,
  kExitInternal = 70,  // a bug: please report it
};

struct CheckOptions {
  std::string file;       // G-code file, "-" = standard input
  std::string moves_csv;  // --moves (empty: none)
  std::string config;     // --config (empty: built-in defaults)
  bool strict = false;
  bool quiet = false;  // no progress display
};
int run_check(const CheckOptions& options);

struct DryRunOptions {
  std::string file;                // G-code file, "-" = standard input
  std::string output;              // -o: the trajectory CSV
  std::string config;              // --config (empty: built-in defaults)
  std::optional<double> rate_hz;   // --rate over control.rate_hz
  bool quiet = false;              // no progress display
};
int run_dry_run(const DryRunOptions& options);

int run_config_show(const std::string& config_file);
int run_config_check(const std::string& config_file);

// The configuration a command runs with: the file given by --config over the defaults, or the
// defaults. On a bad file, prints its one message and returns nothing (exit with kExitUsage).
std::optional<Config> command_config(const std::string& file);

// Set by SIGINT/SIGTERM; long commands poll it and stop cleanly.
bool interrupted();
// SIGUSR1s since the last call: each toggles a print's pause; in `mmprint sim`, each resets the
// simulated bridge (its reset button).
int take_usr1_requests();
void install_signal_handlers();

}  // namespace mmprint::host
