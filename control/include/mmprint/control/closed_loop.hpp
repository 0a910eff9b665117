// The closed loop's two halves on the host: the state estimate from the encoders (the arm's
// joints directly, the platform through the odometry EKF, corrected by the cameras' poses) and the
// controller that turns the planned joint trajectory and that estimate into the five speed bytes.
//
// Encoder counts to joints (nominal geometry — the robot's own errors are what the loop and,
// later, the cameras correct): a wheel rolls 2π·r/N per count, the revolute joint turns
// 2π/(N·worm_ratio), each leadscrew travels lead/N (N = motor.encoder_counts). The 32-bit
// counters wrap: differences are taken modulo 2³². The arm's rates are the counts' differences
// through a first-order filter (30 ms): one count of the vertical screw is 22 µm, 2.2 mm/s at
// 100 Hz. Backlash (drive.backlash): the joint sits somewhere in a gap behind the motor;
// pushed up it follows the gap's lower edge, pushed down its upper one (the simulator's model,
// and Klipper's and Marlin's compensation): the estimate moves only once the motor has taken
// up the gap after a reversal. It starts engaged for motion downwards.
//
// Controller, per period:
//   platform  the tracking law (platform_law.hpp) on the EKF's pose against the planned
//             (x_q, y_q, θ_q, v, ω);
//   arm       its reference is not the plan's arm joints but those that put the nozzle on
//             the planned x_d from where the platform is (the estimate): the arm is a polar
//             manipulator on the platform, so in closed form z_q = z − hplat + ee, r_q the
//             horizontal distance from the arm's base to x_d, θ_q + rot_q its bearing — the
//             arm takes up the platform's errors as far as they are measured; its rates are
//             the difference between the same one and two periods on (the platform advanced
//             by the plan's v, ω): a lead of one period, since a byte takes effect the link's
//             latency plus, on average, half the MD25's 25-ms ramp tick after it is sent;
//             law 1 (PI, arm_control.hpp): the reference rates plus the PI's correction;
//             law 0 (NMPC): the law's acceleration a = ÿ_d − K1·e − K2·ė − δ/B held over one
//             period gives the rate to ask the MD25 for, q'_cmd = q'_d + T·(a − ÿ_d) (the
//             boards regulate speed, not torque);
//   bytes     eq. 37–40 through the motor model, with the arm's loads at the commanded motion.
// The thesis' method (`thesis_method`): the NMPC's torques go through eq. 37 with the planned
// rates, V = R_a·τ/(K_s·K_r) + K_s·K_r·q'_d, then eq. 40, as published.
#pragma once

#include <array>

#include "mmprint/control/arm_control.hpp"
#include "mmprint/control/motor_model.hpp"
#include "mmprint/control/platform_law.hpp"
#include "mmprint/control/pose_fusion.hpp"
#include "mmprint/core/pose_source.hpp"
#include "mmprint/drivers/device.hpp"
#include "mmprint/kinematics/robot_model.hpp"

namespace mmprint::control {

class StateEstimator {
 public:
  explicit StateEstimator(const Config& config);

  // The robot is at q0 when the encoders read `telemetry`.
  void reset(const kinematics::Q& q0, const drivers::Telemetry& telemetry);
  void update(const drivers::Telemetry& telemetry);

  kinematics::Q q() const;  // platform from the EKF, arm from counts
  const Eigen::Vector3d& arm_rates() const { return arm_rates_; }
  // A pose from the cameras, applied at its instant (pose_fusion.hpp).
  PoseFusion::Outcome vision(const TimedPose& measured);
  const PoseFusion& fusion() const { return ekf_; }

 private:
  double per_count_[drivers::kMotors];  // [m, m, rad, m, m] per count
  double backlash_[3];                  // [rad, m, m] drive.backlash
  double filter_time_ = 0.03;           // [s]
  PoseFusion ekf_;
  kinematics::Q q0_ = kinematics::Q::Zero();
  std::array<std::int32_t, drivers::kMotors> start_{}, last_{};
  double last_time_ = 0;
  Eigen::Vector3d arm_ = Eigen::Vector3d::Zero(), arm_rates_ = Eigen::Vector3d::Zero();
};

struct JointReference {
  kinematics::Q q = kinematics::Q::Zero();        // planned q_d
  kinematics::Eta eta = kinematics::Eta::Zero();  // planned η_d over this period
  kinematics::Eta eta_previous = kinematics::Eta::Zero();
  Eigen::Vector3d nozzle = Eigen::Vector3d::Zero();        // [m] planned x_d now
  Eigen::Vector3d nozzle_next = Eigen::Vector3d::Zero();   // and one period later
  Eigen::Vector3d nozzle_ahead = Eigen::Vector3d::Zero();  // and two
};

class Controller {
 public:
  Controller(const Config& config, bool thesis_method = false);

  drivers::MotorCommand step(const JointReference& reference, const StateEstimator& estimate);
  const kinematics::Eta& commanded() const { return eta_; }  // the last η asked for
  int clamped() const { return clamped_; }                   // bytes clamped in the last step

 private:
  Eigen::Vector3d arm_for(const Eigen::Vector3d& nozzle, const Eigen::Vector3d& pose,
                          double rot_near) const;
  Geometry g_;
  JointLimits limits_;
  Eigen::Vector3d arm_rates_ = Eigen::Vector3d::Zero();  // the arm reference's last rates
  bool started_ = false;
  ArmDynamics dynamics_;
  MotorModel motors_;
  PlatformTracking platform_;
  ArmNmpc nmpc_;
  ArmPi pi_;
  int law_;
  bool thesis_;
  double period_;
  kinematics::Eta eta_ = kinematics::Eta::Zero();
  int clamped_ = 0;
};

}  // namespace mmprint::control
