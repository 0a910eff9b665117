// The whole simulated robot: three MD25 boards (0: the wheels, left and right; 1: the revolute
// joint on motor 1; 2: the vertical leadscrew on motor 1, the horizontal on motor 2), their
// five EMG30 motors, the drives and the platform on the floor — with the flaws of sim: in the
// configuration, deterministic for a given sim.seed.
//
// Drives (motor output angle φ to joint coordinate):  rot_q = φ/worm_ratio,  z_q, r_q =
// φ·lead/2π. Each has backlash: the joint follows the motor only once the gap is taken up,
// so after a reversal the motor turns through the gap before the joint moves. Each drive's
// Coulomb friction F is k·F at the motor; the loads' inertia is reflected into the motors
// (J + m·k²); gravity on the vertical screw is a constant torque k·m·g (less than the motor's
// and the nut's friction together: the screw holds the arm at rest).
//
// Platform: each wheel carries r²·(m/4 + I/b²) of the platform's inertia (the diagonal of its
// kinetic energy in the wheel speeds) and rolling resistance c_rr·m·g/2. The ground speed of a
// wheel is its rim speed ω·r_true·(1 − s), with s a first-order random process (slip); the
// platform moves as a unicycle on v = (v_l + v_r)/2, ω = (v_r − v_l)/b_true, and an uneven
// floor adds a heading random walk per √m rolled. sim.faults (faults.hpp) come on and off at
// their times: a wheel's slip, a jammed motor, a dead encoder, a push of the platform.
#pragma once

#include <Eigen/Core>
#include <array>
#include <random>

#include "mmprint/core/config.hpp"
#include "mmprint/sim/faults.hpp"
#include "mmprint/sim/md25.hpp"
#include "mmprint/sim/true_geometry.hpp"

namespace mmprint::sim {

// The truth: q = [x_q, y_q, θ_q, rot_q, z_q, r_q] as the robot really is.
using TrueQ = Eigen::Matrix<double, 6, 1>;

class Robot {
 public:
  static constexpr int kBoards = 3;
  static constexpr double kStep = 1e-3;  // [s] the plant's step (the motors sub-step inside)

  explicit Robot(const Config& config);

  Md25& board(int i) { return boards_[static_cast<std::size_t>(i)]; }
  const Md25& board(int i) const { return boards_[static_cast<std::size_t>(i)]; }

  // Advances the plant by dt [s], in steps of at most kStep.
  void advance(double dt);

  double time() const { return t_; }     // [s] since the start
  const TrueQ& q() const { return q_; }  // the true generalised coordinates
  Eigen::Vector3d nozzle() const;        // [m] world, the true FK of the true q
  double wheel_slip(int i) const { return slip_[static_cast<std::size_t>(i)]; }
  const Faults& faults() const { return faults_; }

 private:
  struct Drive {  // a motor and its joint
    int board, motor;
    double k;         // joint units per motor radian
    double backlash;  // [joint units] the gap
    double offset;    // joint − k·φ when engaged on the upper side of the gap
  };
  void step(double h);

  Config c_;
  Faults faults_;          // sim.faults
  TrueGeometry geometry_;  // the robot as it really is, not as drawn
  std::array<Md25, kBoards> boards_;
  std::array<Drive, 3> drives_{};
  std::array<double, 2> slip_{0, 0};
  double wheel_radius_[2], track_;
  double gravity_torque_;
  TrueQ q_;
  double t_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace mmprint::sim
