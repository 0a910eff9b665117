// From the commanded quasi-velocities to the five MD25 speed bytes: the motor model of the
// thesis (eq. 37–40) with its errata (seed/ERRATA.md).
//
//   eq. 38   ω_m = K_r·q'            motor output-shaft speed from the joint's rate
//   eq. 37   V = R_a·τ_m/K_s + K_s·ω_m   with τ_m = τ/K_r, the joint's load at the motor
//   eq. 40   β = 128 + round((V/K_s) / 0.16)   MD25 mode 0 is offset binary, 128 = stop;
//            0.16 rad/s = 0.02546479 rev/s per step, clamped to 0..255
//
// V/K_s is the speed the motor would turn at unloaded for that voltage: with no load the byte
// is exactly the thesis' ω_m/0.16, and a load (gravity on the vertical screw, inertia) asks
// for the larger byte that makes up the R_a·i drop. K_s and R_a come from the EMG30's data at
// its output shaft: K_s = V_rated/ω_no-load, R_a = V_rated/I_stall.
//
// The reductions K_r: wheels 1/wheel_radius on (v ∓ ω·track/2) (the EMG30 drives its wheel
// directly); the revolute joint the worm ratio; each leadscrew 2π/lead.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "mmprint/core/config.hpp"

namespace mmprint::control {

// Motor order on the bridge, and the columns beta_left .. beta_r of the trajectory CSV.
enum Motor : int { kLeftWheel = 0, kRightWheel, kRotMotor, kZMotor, kRMotor, kMotors };

using MotorVector = std::array<double, kMotors>;

class MotorModel {
 public:
  explicit MotorModel(const Config& config);

  static constexpr double kBetaStep = 0.02546479 * 2 * 3.14159265358979323846;  // [rad/s]

  // eq. 38: [rad/s] output-shaft speeds for η = [v, ω, rot_q', z_q', r_q'].
  MotorVector speeds(const Eigen::Matrix<double, 5, 1>& eta) const;
  // [N·m] output-shaft torques for the joint loads [τ_rot (N·m), F_z (N), F_r (N)]; the wheels'
  // loads are not modelled (zero).
  MotorVector torques(const Eigen::Vector3d& arm_loads) const;
  // eq. 37: [V] the voltage that turns the motor at ω_m against τ_m.
  double voltage(double omega_m, double torque_m) const { return r_a_ * torque_m / k_s_ + k_s_ * omega_m; }
  // eq. 40: the speed byte for that voltage; `clamped` set when it exceeded 0..255.
  std::uint8_t beta(double voltage, bool* clamped = nullptr) const;
  // All five at once.
  std::array<std::uint8_t, kMotors> betas(const Eigen::Matrix<double, 5, 1>& eta,
                                          const Eigen::Vector3d& arm_loads,
                                          int* clamped = nullptr) const;
  // The bytes for one period of commanded motion: η over the period from q, the arm's loads
  // (arm_loads below) from q, η and the change from the previous period's η.
  std::array<std::uint8_t, kMotors> betas_for_motion(const Eigen::Matrix<double, 6, 1>& q,
                                                     const Eigen::Matrix<double, 5, 1>& eta,
                                                     const Eigen::Matrix<double, 5, 1>& eta_previous,
                                                     double period, int* clamped = nullptr) const;

  double k_s() const { return k_s_; }  // [V·s/rad]
  double r_a() const { return r_a_; }  // [Ω]

 private:
  ArmDynamics dynamics_;
  double k_s_, r_a_;
  double wheel_, half_track_;        // 1/wheel_radius [1/m], track/2 [m]
  double k_rot_, k_z_, k_r_;         // [1], [rad/m], [rad/m]
  double steps_per_volt_;            // [1/V] 1/(K_s·0.16 rad/s)
  double steps_per_rate_[kMotors];   // β steps per unit of joint rate (eq. 38, 37, 40)
  double steps_per_load_[kMotors];   // β steps per unit of joint load (N·m or N)
  static std::uint8_t beta_of_steps(double steps, bool* clamped);
};

// The loads of the arm's joints for its motion (platform at rest), in closed form from the
// same bodies as kinematics::arm_dynamics — the column (mass on the axis, inertia I_col), the
// vertical carriage (on the axis), the horizontal arm (mass m_r with its centre at
// ρ = r_q − r_com from the axis, inertia I_r about the vertical through it):
//   τ_rot = (I_col + I_r + m_r·ρ²)·rot'' + 2·m_r·ρ·r'·rot'
//   F_z   = (m_z + m_r)·(z'' + g)
//   F_r   = m_r·(r'' − ρ·rot'²)
// q, qd, qdd: [rot_q, z_q, r_q] and their rates. Checked against the recursive Newton–Euler.
Eigen::Vector3d arm_loads(const ArmDynamics& dynamics, const Eigen::Vector3d& q,
                          const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd);

}  // namespace mmprint::control
