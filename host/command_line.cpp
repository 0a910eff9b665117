// mmprint's command line (CLI11), shared by mmprint and mmprint-vision and compiled once:
// it parses the options and hands over to the commands in host/src.
#include "command_line.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <exception>
#include <system_error>

#include "mmprint/core/stop.hpp"
#include "mmprint/host/plot.hpp"
#include "src/console.hpp"

#ifndef MMPRINT_VERSION
#define MMPRINT_VERSION "0.0.0"
#endif

namespace mmprint::host {

namespace {
constexpr const char* kExitCodes =
    "\nExit status: 0 ok, 1 usage or configuration error, 2 bad input file, 3 the robot's "
    "link failed, 4 print fault (the tolerance missed, a following error), 130 interrupted.";

// The options several commands share, said the same way in each.
void add_gcode_file(CLI::App* cmd, std::string& file) {
  cmd->add_option("file", file, "G-code file ('-' reads standard input)")
      ->required()
      ->type_name("FILE");
}
void add_robot_config(CLI::App* cmd, std::string& config) {
  cmd->add_option("--config", config, "Robot configuration (YAML) over the defaults")
      ->type_name("F");
}
void add_quiet(CLI::App* cmd, bool& quiet) {
  cmd->add_flag("-q,--quiet", quiet, "No progress display");
}
}  // namespace

int run_command_line(int argc, char** argv, const CameraCommands& with) {
  remember_command_line(argc, argv);
  CLI::App app{
      "mmprint — host program of a mobile 3D printer: a differential-drive platform "
      "carrying a three-joint arm that holds the print head.",
      "mmprint"};
  app.set_version_flag("--version", std::string("mmprint ") + MMPRINT_VERSION);
  app.require_subcommand(1);
  app.footer(std::string("Run 'mmprint COMMAND --help' for a command's options.") + kExitCodes);

  CheckOptions check;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Read a G-code file as the machine would; report moves, filament, extents, "
      "layers, print time and every warning");
  add_gcode_file(check_cmd, check.file);
  check_cmd
      ->add_option("--moves", check.moves_csv,
                   "Write the parsed moves as CSV: line,kind,x,y,z,e,feed (world m, e in mm "
                   "of filament, feed in m/s)")
      ->type_name("OUT.csv");
  add_robot_config(check_cmd, check.config);
  check_cmd->add_flag("--strict", check.strict, "Treat warnings as errors");
  check_cmd->add_flag("--no-vision", check.no_vision, "Review the plan as odometry alone");
  check_cmd->add_flag(
      "--no-review", check.no_review,
      "Read the file alone: no plan of the platform's motion and the cameras' view");
  add_quiet(check_cmd, check.quiet);
  check_cmd->footer(kExitCodes);

  DryRunOptions dry;
  CLI::App* dry_cmd = app.add_subcommand(
      "dry-run",
      "Plan a G-code file into the whole robot's motion without moving anything: one CSV row "
      "per control period (planned nozzle, joint positions and speeds, motor bytes)");
  add_gcode_file(dry_cmd, dry.file);
  dry_cmd
      ->add_option("-o,--output", dry.output,
                   "The trajectory CSV: t,line,x_d,y_d,z_d,x,y,z,x_q,y_q,theta_q,rot_q,z_q,r_q,"
                   "v,omega,rot_dot,z_dot,r_dot,beta_left,beta_right,beta_rot,beta_z,beta_r,e "
                   "(SI units, e in mm of filament)")
      ->required()
      ->type_name("OUT.csv");
  add_robot_config(dry_cmd, dry.config);
  dry_cmd->add_option("--rate", dry.rate_hz, "Control rate over control.rate_hz")->type_name("HZ");
  add_quiet(dry_cmd, dry.quiet);
  dry_cmd->footer(kExitCodes);

  PrintOptions print;
  CLI::App* print_cmd = app.add_subcommand(
      "print",
      "Print a G-code file: plan, split the motion between platform and arm, close the loop "
      "on the encoders and drive the five motors (--sim: on the built-in simulated robot)");
  print_cmd
      ->add_option("file", print.file,
                   "G-code file ('-' reads standard input), or a joint-space plan (.yaml, e.g. "
                   "examples/thesis-trajectory.yaml)")
      ->required()
      ->type_name("FILE");
  print_cmd
      ->add_option("--port", print.port,
                   "Serial device of the bridge (e.g. /dev/ttyACM0), or the link `mmprint sim "
                   "--pty-link` made")
      ->type_name("DEV");
  print_cmd->add_flag("--sim", print.sim,
                      "Print on the built-in simulated robot (sim: keys of the configuration)");
  print_cmd->add_flag("--fast", print.fast,
                      "With --sim: as fast as the CPU allows, not in real time");
  print_cmd
      ->add_option("--firmware", print.firmware,
                   "With --sim: the bridge is the firmware's own image in an emulated AVR "
                   "(e.g. build/firmware/bridge_atmega328p.elf)")
      ->type_name("ELF");
  print_cmd
      ->add_option("--truth-log", print.truth_log,
                   "With --sim: the simulated robot's true state per period: "
                   "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e")
      ->type_name("T.csv");
  print_cmd
      ->add_option("--log", print.log,
                   "What the host measured and commanded per period: the estimated and planned "
                   "q, the commanded speeds, the five bytes, the battery")
      ->type_name("L.csv");
  add_robot_config(print_cmd, print.config);
  print_cmd
      ->add_option("--method", print.method,
                   "mmprint (default) or thesis: the thesis' controllers as published, for "
                   "comparison")
      ->check(CLI::IsMember({"mmprint", "thesis"}))
      ->type_name("NAME");
  print_cmd->add_flag("--no-vision", print.no_vision,
                      "Odometry alone: no cameras, whatever vision.enabled says");
  CLI::Option* resume =
      print_cmd
          ->add_option(
              "--resume", print.resume_state,
              "Go on from where a stopped print left off (FILE.resume, or STATE): the nozzle "
              "lifted, brought there, lowered and primed")
          ->expected(0, 1)
          ->type_name("[STATE]");
  print_cmd
      ->add_option("--from-line", print.from_line, "Go on from the start of line N's first move")
      ->check(CLI::PositiveNumber)
      ->type_name("N");
  add_quiet(print_cmd, print.quiet);
  print_cmd->footer(kExitCodes);

  SimOptions sim;
  CLI::App* sim_cmd = app.add_subcommand(
      "sim",
      "Run the simulated robot behind a pseudo-terminal, as the bridge with its three MD25 "
      "boards would answer on a serial port, in real time until stopped (Ctrl-C); kill -USR1 "
      "presses the bridge's reset");
  sim_cmd
      ->add_option("--pty-link", sim.pty_link,
                   "Where to link the pseudo-terminal (then: mmprint print FILE --port PATH)")
      ->required()
      ->type_name("PATH");
  add_robot_config(sim_cmd, sim.config);
  sim_cmd
      ->add_option("--truth-log", sim.truth_log,
                   "The simulated robot's true state at the control rate: "
                   "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e (e: the print head's steps, in mm)")
      ->type_name("T.csv");
  sim_cmd
      ->add_option("--seconds", sim.seconds,
                   "Stop after this much time [s] (default: run until stopped)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("S");
  sim_cmd
      ->add_option("--firmware", sim.firmware,
                   "Run the bridge firmware's own image in an emulated AVR (simavr), with the "
                   "MD25 boards on its I2C bus: e.g. build/firmware/bridge_atmega328p.elf")
      ->type_name("ELF");
  sim_cmd->add_flag("--no-cameras", sim.no_cameras,
                    "Do not serve the cameras' MJPEG streams (served on "
                    "127.0.0.1:sim.camera.stream_port when vision.enabled)");
  sim_cmd->add_flag("-q,--quiet", sim.quiet, "No status line");
  sim_cmd->footer(kExitCodes);

  ReplayOptions replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay",
      "Stream a dry-run's motor bytes and its extruder (the e column) to a bridge at their "
      "times (open loop: no feedback), then stop every motor");
  replay_cmd->add_option("csv", replay.csv, "Trajectory CSV, as written by dry-run")
      ->required()
      ->type_name("TRAJ.csv");
  replay_cmd->add_option("--port", replay.port, "Serial device of the bridge (or a --pty-link)")
      ->required()
      ->type_name("DEV");
  replay_cmd->add_option("--baud", replay.baud, "Baud rate (default 115200)")->type_name("N");
  add_robot_config(replay_cmd, replay.config);
  add_quiet(replay_cmd, replay.quiet);
  replay_cmd->footer(kExitCodes);

  CLI::App* config_cmd = app.add_subcommand("config", "Show or validate the robot configuration");
  config_cmd->require_subcommand(1);
  std::string show_file, check_file;
  CLI::App* show_cmd =
      config_cmd->add_subcommand("show", "Print the effective configuration as YAML");
  show_cmd->add_option("--config", show_file, "Configuration file over the defaults")
      ->type_name("F");
  bool keys_tsv = false;
  CLI::App* keys_cmd = config_cmd->add_subcommand(
      "keys", "List every key: its unit, the range it is read in, its value and its source");
  keys_cmd->add_option("--config", show_file, "Configuration file over the defaults")
      ->type_name("F");
  keys_cmd->add_flag("--tsv", keys_tsv,
                     "One tab-separated line a key: key, kind, count, unit, min, min_open, max, "
                     "value");
  CLI::App* config_check_cmd = config_cmd->add_subcommand("check", "Validate a configuration file");
  config_check_cmd->add_option("file", check_file, "Configuration file (YAML)")
      ->required()
      ->type_name("F");
  config_cmd->footer(kExitCodes);

  CalibrateCamerasOptions cal;
  CLI::App* cal_cmd = app.add_subcommand(
      "calibrate-cameras",
      "Calibrate the stereo pair from views of a printed chessboard held still in front of both "
      "cameras (10-20 poses: near, far, tilted, towards the corners): each camera's intrinsics "
      "and lens distortion, and the right camera's place relative to the left, written into a "
      "configuration file");
  cal_cmd->add_option("--left", cal.left, "The left camera's images (PNG, JPEG, ...), in order")
      ->type_name("IMG...");
  cal_cmd
      ->add_option("--right", cal.right,
                   "The right camera's images of the same views, in the same order")
      ->type_name("IMG...");
  cal_cmd->add_flag("--live", cal.live,
                    "Take the views from the cameras themselves (vision.cameras.*.source): "
                    "each time the board is seen whole and still by both in a new pose");
  cal_cmd->add_option("--views", cal.views, "With --live: how many views (default 15)")
      ->check(CLI::Range(3, 200))
      ->type_name("N");
  cal_cmd
      ->add_option("--timeout", cal.timeout,
                   "With --live: give up after this long without a new view [s] (default 120)")
      ->check(CLI::PositiveNumber)
      ->type_name("S");
  cal_cmd
      ->add_option_function<std::string>(
          "--board",
          [&cal](const std::string& s) {
            int c = 0, r = 0;
            char x = 0, extra = 0;
            if (std::sscanf(s.c_str(), "%d%c%d%c", &c, &x, &r, &extra) != 3 ||
                (x != 'x' && x != 'X') || c < 3 || r < 3 || c > 50 || r > 50 || c == r)
              throw CLI::ValidationError(
                  "--board", fmt::format("'{}': expected COLSxROWS, the inner corners (where four "
                                         "squares meet), 3 to 50 each and not equal (a "
                                         "square board's orientation is ambiguous)",
                                         s));
            cal.cols = c;
            cal.rows = r;
          },
          "The board's inner corners, COLSxROWS (default 9x6: a board of 10 x 7 squares)")
      ->type_name("CxR");
  cal_cmd
      ->add_option("--square", cal.square,
                   "The side of a square as printed [m] (default 0.025; measure it)")
      ->check(CLI::Range(0.001, 1.0))
      ->type_name("M");
  cal_cmd
      ->add_option("--config", cal.config,
                   "The configuration to calibrate: its left camera's place on the platform is "
                   "kept (the board cannot see it); its other keys are copied to the output")
      ->type_name("F");
  cal_cmd
      ->add_option("-o,--output", cal.output,
                   "The configuration file to write (it may be --config's file itself: "
                   "rewritten with the calibration, its comments dropped)")
      ->required()
      ->type_name("OUT.yaml");
  cal_cmd
      ->add_option("--pictures", cal.pictures,
                   "A directory for each view's images with the corners found drawn")
      ->type_name("DIR");
  add_quiet(cal_cmd, cal.quiet);
  cal_cmd->footer(kExitCodes);

  plot::Options plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Draw a trajectory CSV (from dry-run): the nozzle and platform paths seen from above, "
      "the joint positions and the velocities over time against their limits. Or draw a "
      "print's log (print --log) as the thesis' figures 7-14: each joint's error, x_q, y_q "
      "and theta_q over time and their errors (with --truth, against the simulator's truth)");
  plot_cmd
      ->add_option("csv", plot.csv,
                   "Trajectory CSV as written by dry-run, or a print's log (print --log)")
      ->required()
      ->type_name("TRAJ.csv|LOG.csv");
  plot_cmd
      ->add_option("--truth", plot.truth,
                   "With a print's log: the simulator's truth log of the same run (print "
                   "--truth-log), to show the true robot and its errors")
      ->type_name("T.csv");
  plot_cmd->add_option("-o,--output", plot.output, "Image to write: .png or .svg")
      ->required()
      ->type_name("OUT.png|OUT.svg");
  add_robot_config(plot_cmd, plot.config);
  plot_cmd
      ->add_option_function<std::string>(
          "--size",
          [&plot](const std::string& s) {
            if (!parse_plot_size(s, plot.width, plot.height))
              throw CLI::ValidationError(
                  "--size",
                  fmt::format("'{}': expected WxH in pixels, from {}x{} to {}x{}", s,
                              plot::kMinWidth, plot::kMinHeight, plot::kMaxSize, plot::kMaxSize));
          },
          "Image size in pixels (default 1600x1200)")
      ->type_name("WxH");
  plot_cmd->footer(kExitCodes);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }

  install_signal_handlers();
  try {
    if (check_cmd->parsed()) return run_check(check, with.cameras);
    if (dry_cmd->parsed()) return run_dry_run(dry);
    if (print_cmd->parsed()) {
      print.resume = resume->count() > 0;
      return run_print(print, with.cameras);
    }
    if (show_cmd->parsed()) return run_config_show(show_file);
    if (keys_cmd->parsed())
      return run_config_show(show_file, keys_tsv ? ConfigView::keys_tsv : ConfigView::keys);
    if (config_check_cmd->parsed()) return run_config_check(check_file);
    if (plot_cmd->parsed()) return launch_plot(plot);
    if (sim_cmd->parsed()) return run_sim(sim, with.cameras);
    if (replay_cmd->parsed()) return run_replay(replay);
    if (cal_cmd->parsed())  // mmprint-vision has the cameras: mmprint hands itself over
      return with.calibrate != nullptr ? with.calibrate(cal) : run_with_cameras();
  } catch (const Stopped&) {  // a signal ended a wait; what was written is removed
    fmt::print(stderr, "mmprint: interrupted; no output written\n");
    return kExitInterrupted;
  } catch (const std::system_error& e) {
    // Standard output closed under us (`mmprint check F | head`): the run ends as if
    // interrupted, its outputs removed; a message may have nowhere to go.
    if (e.code().value() == EPIPE) return kExitInterrupted;
    fmt::print(stderr, "mmprint: internal error: {}\n", e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mmprint: internal error: {}\n", e.what());
    return kExitInternal;
  }
  return kExitUsage;
}

}  // namespace mmprint::host
