// What the controllers and the robot's hardware interface exchange, in joint space and SI
// units: the controllers never see a byte or an encoder count (drivers/ turns these into the
// MD25's and back).
#pragma once

#include <Eigen/Core>
#include <array>

namespace mmprint {

// η = [v, ω, rot_q', z_q', r_q'] [m/s, rad/s, rad/s, m/s, m/s] (eq. 8's dots: velocities).
using QuasiVelocity = Eigen::Matrix<double, 5, 1>;

// One control period's command to the joints.
struct JointCommand {
  QuasiVelocity eta = QuasiVelocity::Zero();  // the motion asked for over the period
  // [N·m, N, N] the loads of the arm's joints (rot_q, z_q, r_q) at that motion: the torque
  // feed-forward, which only a board that does not regulate speed can use.
  Eigen::Vector3d loads = Eigen::Vector3d::Zero();
};

// What the encoders say, in joint space: each joint's travel since the interface's reset.
struct JointReading {
  double time = 0;                // [s] the device's clock at the reading
  std::array<double, 2> wheel{};  // [m] the left and right wheels' rims rolled
  // [rad, m, m] rot_q, z_q, r_q as their motors have moved them (before any backlash).
  Eigen::Vector3d arm = Eigen::Vector3d::Zero();
  double battery = 0;                // [V]
  std::array<double, 5> currents{};  // [A] each motor's, in the bridge's motor order
};

}  // namespace mmprint
