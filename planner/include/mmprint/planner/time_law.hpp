// The time law of one move: how far along its path the nozzle is at each instant.
//
// Piecewise-cubic position (constant-jerk pieces), the shape of the thesis' cubic trajectories
// (section 3.2) made to join at speed: a speed change from v_a to v_b is an S-curve whose
// acceleration rises linearly to its peak and falls back to zero (two cubic pieces), then the
// move cruises (linear), then it slows on the mirror image. Speed and acceleration are
// continuous inside the move; at its ends the acceleration is zero and the speed is the
// lookahead's entry and exit speed, so the path speed is continuous from move to move.
//
// A speed change of Δv with peak acceleration a_peak lasts T = 2·Δv/a_peak and covers
// (v_a + v_b)·T/2 = (v_b² − v_a²)/(2·a_mean) with a_mean = a_peak/2: the lookahead plans with
// the mean acceleration and the S-curve never exceeds twice it. The jerk is 4·Δv/T² =
// a_peak²/Δv: largest for the smallest speed changes, which are also the shortest.
#pragma once

namespace mmprint::planner {

struct PathState {
  double s = 0;  // [m] distance along the path
  double v = 0;  // [m/s]
  double a = 0;  // [m/s²]
};

class TimeLaw {
 public:
  TimeLaw() = default;
  // length [m] > 0; v_entry, v_exit, v_max [m/s] with v_entry, v_exit ≤ v_max and
  // |v_exit² − v_entry²| ≤ 2·a_mean·length (what the lookahead guarantees; a small excess is
  // absorbed by lowering the exit speed); a_mean [m/s²] > 0.
  TimeLaw(double length, double v_entry, double v_exit, double v_max, double a_mean);

  double duration() const { return t_acc_ + t_cruise_ + t_dec_; }  // [s]
  double length() const { return length_; }
  double v_peak() const { return v_peak_; }
  double v_entry() const { return v0_; }
  double v_exit() const { return v1_; }
  double a_peak() const { return 2 * a_mean_; }
  double t_accel() const { return t_acc_; }  // [s] the speed change at the start
  double t_decel() const { return t_dec_; }  // [s] and at the end

  // The state at t in [0, duration()] (clamped outside).
  PathState at(double t) const;

 private:
  double length_ = 0, v0_ = 0, v1_ = 0, v_peak_ = 0, a_mean_ = 0;
  double t_acc_ = 0, t_cruise_ = 0, t_dec_ = 0;
  double s_acc_ = 0, s_cruise_ = 0;  // [m] distance at the end of each phase
};

}  // namespace mmprint::planner
