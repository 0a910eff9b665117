// Lookahead velocity planning over the Move stream: each move's cruise speed from its feed and
// the machine's limits, junction speeds from the junction-deviation (centripetal) model of
// Marlin and Klipper, capped for short zig-zag moves, and entry/exit speeds reachable at the
// move's acceleration in both directions. The nozzle passes exactly through every corner (the
// corner only limits the speed). Memory is bounded: at most `capacity` moves wait.
//
// Junction at the angle θ between the incoming and the reversed outgoing direction, with
// s = sin(θ/2), for junction deviation δ and acceleration a:
//   v² ≤ a·δ·s/(1 − s)                       (the arc of deviation δ, Marlin and Klipper)
//   v² ≤ ½·L·tan(θ/2)·a  for both moves     (that arc fits in half of each move: Klipper's cap,
//                                             which keeps short zig-zags slow)
// A move is released once no later move can change its speeds: when, seen from the end of the
// queue, some later move's entry is capped by its own junction rather than by having to stop
// at the end of the queue. A full queue releases its oldest move as planned for a stop at the
// end, which is safe, only slower.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mmprint/core/job.hpp"
#include "mmprint/planner/joint_caps.hpp"

namespace mmprint::planner {

// A move with its speed profile (trapezoid bounds; the time law shapes it).
struct PlannedMove {
  Move move;
  double length = 0;  // [m] of the nozzle path, or of filament for an E-only move
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit; zero for an E-only move
  double v_max = 0;        // [m/s] cruise speed cap (feed, axis, extrusion and joint limits)
  double accel = 0;        // [m/s²] along the path, as the passes use it (see accel_fraction)
  double v_cartesian = 0;  // [m/s] the cap from the feed and the Cartesian limits alone
  CapSource slowed_by = CapSource::none;  // the joint whose limit lowered v_max, if any
  double junction_v2 = 0;  // [m²/s²] cap on the entry speed² from the junction model
  double v_entry = 0;      // [m/s] planned
  double v_exit = 0;       // [m/s] planned
};

class Lookahead {
 public:
  explicit Lookahead(std::size_t capacity = 512);

  void set_limits(const MotionLimits& limits);  // applies to the moves pushed afterwards
  // The joints' limits on the nozzle's speed, acceleration and corners (default: none).
  void set_joint_caps(const JointCaps& caps) { caps_ = caps; }
  // The share of each move's acceleration limit the passes plan with: 1 for a trapezoid,
  // ½ for the S-curve of time_law.hpp, whose peak is twice its mean.
  void set_accel_fraction(double fraction) { accel_fraction_ = fraction; }
  // Adds a move (a zero-length one is dropped). pop() every final move before the next push:
  // a full queue always has one, and push() on a full queue throws std::logic_error.
  void push(const Move& move);
  void flush();  // end of the stream or a barrier (dwell, wait): the queue ends at rest

  // The next move whose speeds are final, or false if none is yet.
  bool pop(PlannedMove& out);

  std::size_t queued() const { return count_; }
  std::size_t capacity() const { return queue_.size(); }

 private:
  PlannedMove& at(std::size_t i) { return queue_[(head_ + i) % queue_.size()]; }
  void plan();  // backward and forward passes; marks how many moves are final

  std::vector<PlannedMove> queue_;
  std::vector<double> back_;  // the backward pass' entry speeds², one per slot
  std::size_t head_ = 0, count_ = 0;
  std::size_t final_ = 0;  // moves at the front whose speeds are final
  bool flushed_ = false;   // the queue ends at rest for good (until the next push)
  std::size_t pushed_since_plan_ = 0;
  MotionLimits limits_;
  JointCaps caps_;
  double accel_fraction_ = 1.0;
  bool have_released_ = false;
  PlannedMove last_released_;
};

}  // namespace mmprint::planner
