// `mmprint print`: the closed loop on a robot — for now the built-in simulator (in process,
// behind the drivers::Device seam the serial link will also implement).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/core/pose_source.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/planner/joint_trajectory.hpp"

namespace mmprint::sim {
class Robot;
}

namespace mmprint::host {

class Progress;

struct PrintOptions {
  std::string file;
  std::string port;       // --port DEV (the serial link: not yet)
  bool sim = false;       // --sim: the built-in simulator
  bool fast = false;      // --fast: as fast as the CPU allows
  std::string truth_log;  // --truth-log T.csv: the simulated robot's true state
  std::string log;        // --log L.csv: what the host measured and commanded
  std::string config;
  std::string method = "mmprint";  // --method: mmprint or thesis (as published)
  std::string firmware;            // --firmware ELF: with --sim, the bridge's own image
  bool no_vision = false;          // --no-vision: odometry alone, whatever vision.enabled says
  bool quiet = false;
};
int run_print(const PrintOptions& options);

struct PrintRun {
  bool fast = true;
  std::string truth_log, log;
  bool thesis_method = false;
  // The simulator behind a pseudo-terminal and the host on the real serial stack (true), or
  // the simulator called in process behind the same Device seam (false).
  bool serial_stack = false;
  // With serial_stack: the bridge is this firmware image in an emulated AVR (empty: the
  // bridge's logic compiled in).
  std::string firmware;
  // The terminal's keys (if standard input is one): p or space pauses and resumes, x stops
  // every motor at once. SIGUSR1 pauses and resumes in any case.
  bool keys = false;
  // The cameras: made for the plant (its true robot given when simulated, else null); none
  // for odometry alone.
  std::function<std::unique_ptr<PoseSource>(const sim::Robot* truth)> vision;
};

struct PrintReport {
  double duration = 0;  // [s] simulated
  double wall = 0;      // [s]
  double rms = 0, p95 = 0, max = 0;  // [m] true nozzle against the plan while extruding
  std::uint64_t extruding_samples = 0;
  std::uint64_t last_line = 0;
  double final_error = 0;  // [m]
  std::uint64_t beta_clamped = 0;
  bool interrupted = false;  // stopped early: Ctrl-C, or `failure`
  std::string failure;       // why the robot could not go on ("" if it could)
  std::string link;          // the bridge link's figures ("" without one)
  // The platform's estimate against the true pose (simulator only), every period.
  double pose_rms = 0, pose_max = 0;  // [m] position
  double heading_rms = 0;             // [rad]
  std::string vision;                 // the cameras' figures ("" without them)
  std::uint64_t vision_applied = 0, vision_gated = 0;
};

// The whole print on the simulator (in process); the logs written when named.
PrintReport print_on_sim(gcode::Reader& reader, const Config& config, const PrintRun& run,
                         Progress* progress = nullptr);
// A joint-space plan (examples/thesis-trajectory.yaml) on the simulator: the nozzle's error
// counts over every period (there is no extrusion).
PrintReport print_joints_on_sim(planner::JointTrajectory& trajectory, const Config& config,
                                const PrintRun& run);

}  // namespace mmprint::host
