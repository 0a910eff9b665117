// The `mmprint` commands: each turns its options into a run of the runtime, says how it went
// and returns the process exit code; only main() exits.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/core/exit_code.hpp"
#include "mmprint/runtime/cameras.hpp"

namespace mmprint::host {

struct CheckOptions {
  std::string file;       // G-code file, "-" = standard input
  std::string moves_csv;  // --moves (empty: none)
  std::string config;     // --config (empty: built-in defaults)
  bool strict = false;
  bool no_vision = false;  // --no-vision: the plan reviewed as odometry alone
  bool no_review = false;  // --no-review: the file read alone, its plan not made
  bool quiet = false;      // no progress display
};
// `cameras.in_view` (mmprint-vision's) reviews the plan against the target map.
int run_check(const CheckOptions& options, const runtime::Cameras& cameras);

struct DryRunOptions {
  std::string file;               // G-code file or joint plan, "-" = standard input
  std::string output;             // -o: the trajectory CSV
  std::string config;             // --config (empty: built-in defaults)
  std::optional<double> rate_hz;  // --rate over control.rate_hz
  bool quiet = false;             // no progress display
};
int run_dry_run(const DryRunOptions& options);

struct PrintOptions {
  std::string file;
  std::string port;       // --port DEV
  bool sim = false;       // --sim: the built-in simulator
  bool fast = false;      // --fast: as fast as the CPU allows
  std::string truth_log;  // --truth-log T.csv: the simulated robot's true state
  std::string log;        // --log L.csv: what the host measured and commanded
  std::string config;
  std::string method = "mmprint";  // --method: mmprint or thesis (as published)
  std::string firmware;            // --firmware ELF: with --sim, the bridge's own image
  bool no_vision = false;          // --no-vision: odometry alone, whatever vision.enabled says
  bool resume = false;             // --resume [STATE]: from where FILE.resume (or STATE) says
  std::string resume_state;
  std::uint64_t from_line = 0;  // --from-line N (0: from the start)
  bool quiet = false;
};
// `cameras`: what this executable has of them (none in mmprint itself: a print that needs
// them hands itself over to mmprint-vision).
int run_print(const PrintOptions& options, const runtime::Cameras& cameras);

struct SimOptions {
  std::string pty_link;  // --pty-link PATH: where the pseudo-terminal's slave is linked
  std::string config;
  std::string truth_log;    // --truth-log T.csv: the true state at the control rate
  double seconds = 0;       // --seconds: stop after this much simulated time (0: when stopped)
  std::string firmware;     // --firmware ELF: the bridge is this image in an emulated AVR
  bool no_cameras = false;  // --no-cameras: no MJPEG streams of the simulated cameras
  bool quiet = false;
};
// Serves the protocol on the pseudo-terminal in real time until SIGINT/SIGTERM (or --seconds);
// SIGUSR1 resets the bridge. With vision.enabled and sim.camera.stream_port, the cameras'
// MJPEG streams too.
int run_sim(const SimOptions& options, const runtime::Cameras& cameras);

struct ReplayOptions {
  std::string csv;   // a dry-run's trajectory CSV
  std::string port;  // --port DEV
  std::string config;
  unsigned baud = 115200;
  bool quiet = false;
};
int run_replay(const ReplayOptions& options);

// `config show` (the YAML), `config keys` (a table), `config keys --tsv`.
enum class ConfigView { yaml, keys, keys_tsv };
int run_config_show(const std::string& config_file, ConfigView view = ConfigView::yaml);
int run_config_check(const std::string& config_file);

// `mmprint calibrate-cameras`: the stereo pair's calibration from chessboard views (image
// files, or live from the configuration's cameras), written into a configuration file. Runs
// in mmprint-vision (calib3d, imgcodecs, videoio); mmprint hands the command over.
struct CalibrateCamerasOptions {
  std::vector<std::string> left, right;  // image files of each camera, paired in order
  bool live = false;                     // --live: views taken from vision.cameras.*.source
  int views = 15;                        // --views: how many, live
  double timeout = 120;    // [s] --timeout: live, give up without a new view for this long
  int cols = 9, rows = 6;  // --board COLSxROWS: inner corners
  double square = 0.025;   // [m] --square: a square's side
  std::string config;      // --config F: the configuration the calibration goes into
  std::string output;      // -o OUT.yaml (may be F itself)
  std::string pictures;    // --pictures DIR: each view with the corners found
  bool quiet = false;
};
int run_calibrate_cameras(const CalibrateCamerasOptions& options);  // mmprint-vision's

// The configuration a command runs with: the file given by --config over the defaults, or the
// defaults. On a bad file, prints its one message and returns nothing (exit with kExitUsage).
std::optional<Config> command_config(const std::string& file);

// The command line, kept by main() for the hand-over.
void remember_command_line(int argc, char** argv);
// Runs mmprint-vision (beside this executable) with the same command line; returns only if it
// cannot (with the exit status to give).
int run_with_cameras();

}  // namespace mmprint::host
