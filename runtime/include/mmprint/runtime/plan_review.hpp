// What `mmprint check` says of a job's plan before it runs: the stretches where the nozzle
// prints while the platform drives (the part there is beyond what the arm reaches from where
// the platform stands, control.ik.leash), and those where the platform stands where the
// cameras see fewer than two targets of the map (odometry alone: how far it rolls, and the
// drift the odometry's own error model expects by the stretch's end).
//
// Both matter to the print: the largest errors of the simulated prints sit where the platform
// drives while the nozzle extrudes (its heading estimate moves in steps of an encoder count,
// 3.5 mrad between the wheels, and the arm chases them), and a blind stretch rides on odometry
// whose error grows with the distance rolled (control.odometry.wheel_noise).
//
// The review takes the plan's periods as the dry run makes them (plan.hpp), so it sees what
// the robot will be asked to do, not a guess from the G-code alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mmprint/control/odometry_ekf.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/runtime/cameras.hpp"
#include "mmprint/runtime/plan.hpp"

namespace mmprint::runtime {

struct PlanStretch {
  std::uint64_t first_line = 0, last_line = 0;  // G-code lines (0: before the first)
  double start = 0, end = 0;                    // [s] plan time
  double extruded = 0;                          // [m] nozzle path extruded in it
  double driven = 0;                            // [m] the wheel-axis centre's path in it
  double turned = 0;                            // [rad] the platform's turning in it
  // Blind stretches: the odometry's 1-σ error by the stretch's end, from a pose known exactly
  // at its start (control.odometry's model, the encoders' count resolution).
  double drift_position = 0;  // [m] along the worst direction
  double drift_heading = 0;   // [rad]
  double drift_nozzle = 0;    // [m] at the nozzle: the position's and the lever arm's
};

class PlanReview {
 public:
  // Stretches closer than this in plan time are one: a skirt's loop is one stretch, not a
  // stretch per corner.
  static constexpr double kJoin = 1.0;  // [s]
  // The path leaves the arm's reach in a period when it drags the guide's leash point more
  // than this (a rounding's worth): the platform is sent after it.
  static constexpr double kLeashStill = 1e-9;  // [m] per period
  // A pose is looked at again when the platform has moved this much since (the targets in
  // view do not change within it: 10 cm apart on the map's walls, a metre away).
  static constexpr double kLookAgain = 2e-3;         // [m]
  static constexpr double kLookAgainHeading = 4e-3;  // [rad]

  // `in_view` empty: no cameras (vision.enabled 0, print --no-vision) — the whole job is blind.
  PlanReview(const Config& config, TargetsInView in_view);

  void add(const PlanPoint& p);
  void finish();

  const std::vector<PlanStretch>& driving() const { return driving_; }
  const std::vector<PlanStretch>& blind() const { return blind_; }
  double extruded() const { return extruded_; }  // [m] the whole job's extruded nozzle path
  bool has_cameras() const { return bool(in_view_); }

 private:
  struct Open {
    bool on = false;
    PlanStretch s;
    double last_t = 0;  // [s] the last period in it
  };
  void extend(Open& open, std::vector<PlanStretch>& done, bool now, const PlanPoint& p,
              double extruded, double driven, double turned);
  void close(Open& open, std::vector<PlanStretch>& done);
  void drift(PlanStretch& s) const;

  double track_;
  TargetsInView in_view_;
  control::OdometryEkf odometry_;
  bool first_ = true, seen_ = false;
  PlanPoint last_;
  Eigen::Vector3d looked_at_ = Eigen::Vector3d::Constant(1e300);
  double extruded_ = 0;
  Open drive_, dark_;
  std::vector<PlanStretch> driving_, blind_;
};

// The job in `file` (a regular file or a joint plan: it is read again, its diagnostics left to
// the caller's own reading) planned as dry-run plans it, each period into a review. Throws
// InputError where the plan refuses the job. `progress` (may be empty): the bytes read.
PlanReview review_job(const std::string& file, const Config& config, TargetsInView in_view,
                      const std::function<void(std::uint64_t)>& progress = nullptr);

// What check reports of a review: its rows (key, text; an empty key continues the row above)
// and a warning at the first line of each stretch (`file` names them).
struct ReviewReport {
  std::vector<std::pair<std::string, std::string>> rows;
  std::vector<gcode::Diagnostic> warnings;
};
ReviewReport report(const PlanReview& review, const std::string& file, const Config& config);

}  // namespace mmprint::runtime
