// A trajectory given in the generalised coordinates instead of by G-code: pieces one after the
// other, each moving some coordinates by given amounts on the thesis' cubic time law
//   c(τ) = c₀ + Δ·(3τ² − 2τ³),  τ = (t − t₀)/T  (zero speed at both ends; section 3.2),
// sampled at the control rate. The platform moves as a unicycle can: `forward` along its
// heading and `turn` about its wheel-axis centre, both on the same law (together: an arc).
// This is how the thesis tested the robot — one joint at a time — and what
// examples/thesis-trajectory.yaml replays.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mmprint/core/config.hpp"

namespace mmprint::planner {

struct JointPiece {
  double duration = 0;  // [s] > 0
  double forward = 0;   // [m] platform travel along its heading
  double turn = 0;      // [rad] platform heading change
  double rot = 0;       // [rad] revolute joint change
  double z = 0;         // [m] vertical leadscrew change
  double r = 0;         // [m] horizontal leadscrew change
  std::uint64_t line = 0;  // where the piece is written (the CSV's `line`)
};

struct JointSample {
  double t = 0;  // [s]
  std::uint64_t line = 0;
  Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();  // [x_q, y_q, θ_q, rot, z, r]
  Eigen::Matrix<double, 5, 1> eta = Eigen::Matrix<double, 5, 1>::Zero();  // over the next period
};

// A piece that would leave a stroke or pass a velocity or acceleration limit.
struct JointLimitViolation {
  std::size_t piece = 0;
  std::string what;  // "rot_q peaks at 0.6 rad/s, above its 0.55 rad/s limit: make it last ≥ 11 s"
};

class JointTrajectory {
 public:
  JointTrajectory(const Eigen::Matrix<double, 6, 1>& start, std::vector<JointPiece> pieces,
                  double rate_hz);

  double duration() const { return duration_; }
  const std::vector<JointPiece>& pieces() const { return pieces_; }

  // Every piece against the strokes and the velocity and acceleration limits (the cubic law
  // peaks at 1.5·Δ/T in speed and 6·Δ/T² in acceleration).
  std::vector<JointLimitViolation> check(const JointLimits& limits) const;

  // The planned coordinates at time t (clamped to [0, duration]).
  Eigen::Matrix<double, 6, 1> at(double t, std::uint64_t* line = nullptr) const;

  // The sample at the next tick, with η the secant over the period to the tick after it (so
  // that the sampled q follow from η exactly); false after the last tick (at or past the end).
  bool next(JointSample& out);

 private:
  std::vector<JointPiece> pieces_;
  std::vector<Eigen::Matrix<double, 6, 1>> starts_;  // q at the start of each piece
  std::vector<double> t0_;
  double duration_ = 0, rate_;
  std::uint64_t tick_ = 0;
  bool done_ = false;
};

}  // namespace mmprint::planner
