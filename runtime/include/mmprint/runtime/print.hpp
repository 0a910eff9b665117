// The closed loop on a robot and its executive: a plan's periods in, the robot driven through
// them — per control period the joints' readings → the state estimate (odometry EKF, the
// cameras) → the controllers → the MD25 interface's bytes → the machine — with pause and
// resume (the plan's clock slows to a stop along the path and back), the emergency stop, the
// plan's M112, the machine's failures, and the run's figures.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/cameras.hpp"
#include "mmprint/runtime/machine.hpp"
#include "mmprint/runtime/operator.hpp"
#include "mmprint/runtime/plan.hpp"
#include "mmprint/runtime/resume.hpp"

namespace mmprint::runtime {

struct PrintOptions {
  bool thesis_method = false;  // the thesis' controllers as published, for comparison
  // The nozzle's error counted every period (a joint plan, which extrudes nothing), not
  // only while extruding.
  bool every_period = false;
  std::string truth_log;  // the simulator's true state per period (T.csv), or none
  std::string log;        // what the host measured and commanded per period (L.csv), or none
  std::vector<std::string> inputs;  // the files the run reads, which the logs may not replace
  // The cameras, made once the machine is there (its true pose given when it is simulated);
  // none: odometry alone.
  std::function<std::unique_ptr<PoseSource>(const Machine& machine)> cameras;
};

// Where a print is, for its progress display.
struct PrintProgress {
  std::uint64_t bytes_read = 0, line = 0;
  int layer = 0;
  bool pausing = false, paused = false;
  std::string fault;  // why the print paused by itself ("" unless it did)
};

struct PrintReport {
  double duration = 0;               // [s] of the machine's clock
  double wall = 0;                   // [s]
  double rms = 0, p95 = 0, max = 0;  // [m] nozzle against the plan (true, or the estimate's FK)
  bool p95_exact = true;             // false past 2^24 periods: from bins 0.01 % wide
  std::uint64_t samples = 0;         // periods those count
  std::uint64_t last_line = 0;
  double final_error = 0;  // [m]
  std::uint64_t beta_clamped = 0;
  bool interrupted = false;  // stopped early: Ctrl-C, an emergency stop, `failure`
  std::string failure;       // why the print stopped before its end ("" if it did not)
  bool bad_input = false;    // the failure is the file's (an InputError at its line)
  bool fault = false;        // the failure is a print fault: a following error, a lost estimate
  double fault_time = 0;     // [s] of the machine's clock, when it paused the print
  // Stopped early inside the job: where the plan stood (the nozzle planned there, the file's
  // filament count), for FILE.resume (resume.hpp).
  std::optional<ResumePoint> stopped;
  std::vector<std::pair<std::string, std::string>> machine;  // the machine's own lines
  bool truth = false;                 // the figures below are against the simulator's truth
  double pose_rms = 0, pose_max = 0;  // [m] the platform's estimate against the truth
  double heading_rms = 0;             // [rad]
  std::string vision;                 // the cameras' figures ("" without them)
  std::uint64_t vision_applied = 0, vision_gated = 0;
  std::uint64_t vision_relocalised = 0;   // times the cameras' pose replaced the estimate
  std::uint64_t vision_inconsistent = 0;  // refused poses that disagreed with the one before
  double vision_longest_refused = 0;      // [s]
  // [s] of the machine's clock: each stretch longer than kVisionGap without a pose fused (its
  // start: the last pose fused before it, or the print's start).
  std::vector<std::pair<double, double>> vision_gaps;
  static constexpr double kVisionGap = 1.0;  // [s]: 15 frame pairs
};

// Runs the plan on the machine to its end, or until the operator, the machine or the file
// stops it (then every motor stops and the report says why). Throws DeviceError when the
// machine cannot be set up.
PrintReport print(Plan& plan, Machine& machine, const Config& config, const PrintOptions& options,
                  const Operator& op,
                  const std::function<void(const PrintProgress&)>& progress = nullptr);

// The plan printed on the simulated robot in process, as fast as the CPU allows, the robot
// standing where the plan starts: what the tests and the figures' programs run.
PrintReport simulate(Plan& plan, const Config& config, const PrintOptions& options = {});

// The cameras of a print on `machine`, from `cameras` (which must outlive the print): the
// simulator's rendered from its true pose — in real time served as MJPEG and read back
// through the capture code of a real robot's cameras, as `mmprint sim`'s are — or a real
// robot's configured sources. None when `cameras` cannot make them.
std::function<std::unique_ptr<PoseSource>(const Machine&)> print_cameras(const Cameras& cameras,
                                                                         const Config& config,
                                                                         bool simulated, bool fast);

}  // namespace mmprint::runtime
