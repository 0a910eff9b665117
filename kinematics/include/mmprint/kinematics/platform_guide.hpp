// Where the platform should be while the nozzle prints: the secondary objective that carries
// the arm along so that it never runs out of reach, whatever the size of the part.
//
// A leash point c follows the nozzle: it stays put while the nozzle is within `leash` of it
// and is dragged along when the nozzle goes further. Small features (a 20 mm infill patch)
// therefore never move the platform — the arm prints them — while long paths drag c, and the
// platform with it, along their general direction. c and the direction it moves in pass
// through critically damped second-order filters, so that the reference has continuous
// velocities and bounded accelerations (no wheel-speed steps at corners); the reference
// heading θ_r is the filtered direction, and the reference position puts the arm at its
// preferred posture about the filtered point c_f:
//   b_r = c_f − R(θ_r)·p*,   p* the nozzle's offset from the wheel-axis centre at that posture.
// The platform's preferred (v, ω) come from Kanayama's tracking law (Kanayama et al., ICRA
// 1990), its heading term made independent of v_r so that a standing platform still turns:
//   v = v_r·cos e_θ + k_x·e_x,   ω = ω_r + v_r·k_y·e_y + k_θ·sin e_θ,
// with (e_x, e_y) = R(−θ)·(b_r − b) and e_θ = θ_r − θ. The inverse kinematics meets the nozzle
// task exactly and uses these only in its null space, so a lagging platform costs arm stroke,
// never print accuracy.
#pragma once

#include <limits>

#include "mmprint/kinematics/dls_ik.hpp"

namespace mmprint::kinematics {

struct GuideOptions {
  double leash = 0.03;          // [m] how far the nozzle may go before it drags the platform
  double position_omega = 1.5;  // [rad/s] natural frequency of the filter of c
  double heading_omega = 1.0;   // [rad/s] natural frequency of the filter of θ_r
  double max_turn_rate = 0.3;   // [rad/s] fastest change of θ_r
  double max_turn_accel = 0.5;  // [rad/s²] largest angular acceleration of θ_r
  double min_speed = 1e-4;      // [m/s] below it the leash is taken as standing still
  double k_x = 0.5;             // [1/s]
  double k_y = 4.0;             // [1/m²]
  double k_theta = 1.0;         // [1/s]

  static GuideOptions from_config(const Config& config);  // control.ik.leash and the filters
};

class PlatformGuide {
 public:
  PlatformGuide(const RobotModel& model, const IkOptions& ik, const GuideOptions& options = {});

  // Starts from the robot's current pose: the leash at the nozzle, θ_r the platform's heading.
  void reset(const Q& q);

  // Advances the reference by one period for the desired nozzle position and fills the
  // platform's preferred (v, ω) into `in`.
  void update(const Q& q, const Zeta& x_desired, IkInput& in);

  double heading() const { return theta_r_; }  // [rad] θ_r
  Eigen::Vector2d leash_point() const { return c_; }

 private:
  const RobotModel& model_;
  IkOptions ik_;
  GuideOptions o_;
  Eigen::Vector2d offset_;  // p*: preferred nozzle offset from the wheel-axis centre
  Eigen::Vector2d c_ = Eigen::Vector2d::Zero();    // the leash point
  Eigen::Vector2d c_f_ = Eigen::Vector2d::Zero();  // filtered, and its velocity:
  Eigen::Vector2d c_f_dot_ = Eigen::Vector2d::Zero();
  double theta_r_ = 0, omega_r_ = 0;
  double trig_theta_ = std::numeric_limits<double>::quiet_NaN();  // θ_r of cos_r_, sin_r_
  double cos_r_ = 1, sin_r_ = 0;
};

}  // namespace mmprint::kinematics
