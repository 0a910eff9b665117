// The closed loop's two halves on the host: the state estimate from the joints' readings (the
// arm's joints directly, the platform through the odometry EKF, corrected by the cameras'
// poses) and the controller that turns the planned joint trajectory and that estimate into
// the joints' command — joint space and SI units on both sides (drivers/md25_interface turns
// them into the boards' bytes and back).
//
// Readings to joints (nominal geometry — the robot's own errors are what the loop and the
// cameras correct): each joint's travel since the start, from its motor's encoder. The arm's
// rates are the readings' differences through a first-order filter (30 ms): one count of the
// vertical screw is 22 µm, 2.2 mm/s at 100 Hz. Backlash (drive.backlash): the joint sits
// somewhere in a gap behind the motor; pushed up it follows the gap's lower edge, pushed down
// its upper one (the simulator's model, and Klipper's and Marlin's compensation): the estimate
// moves only once the motor has taken up the gap after a reversal. It starts engaged for
// motion downwards.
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
//             by the plan's v, ω): a lead of one period, since a command takes effect the
//             link's latency plus, on average, half the MD25's 25-ms ramp tick after it is sent;
//             law 1 (PI, arm_control.hpp): the reference rates plus the PI's correction;
//             law 0 (NMPC): the law's acceleration a = ÿ_d − K1·e − K2·ė − δ/B held over one
//             period gives the rate to ask the MD25 for, q'_cmd = q'_d + T·(a − ÿ_d) (the
//             boards regulate speed, not torque);
//   loads     the arm's loads at the commanded motion (arm_loads.hpp), the torque
//             feed-forward of a board that does not regulate speed.
// The thesis' method (`thesis_method`): the planned rates, with the NMPC's torques as the
// loads — eq. 37's voltage, V = R_a·τ/(K_s·K_r) + K_s·K_r·q'_d, as published (it needs the
// boards' regulation off to mean what it says).
#pragma once

#include <array>

#include "mmprint/control/arm_control.hpp"
#include "mmprint/control/platform_law.hpp"
#include "mmprint/control/pose_fusion.hpp"
#include "mmprint/core/joint_space.hpp"
#include "mmprint/core/pose_source.hpp"
#include "mmprint/kinematics/robot_model.hpp"

namespace mmprint::control {

class StateEstimator {
 public:
  explicit StateEstimator(const Config& config);

  // The robot is at q0 when the joints read `reading`.
  void reset(const kinematics::Q& q0, const JointReading& reading);
  void update(const JointReading& reading);

  kinematics::Q q() const;  // platform from the EKF, arm from its readings
  const Eigen::Vector3d& arm_rates() const { return arm_rates_; }
  // A pose from the cameras, applied at its instant (pose_fusion.hpp).
  PoseFusion::Outcome vision(const TimedPose& measured);
  const PoseFusion& fusion() const { return ekf_; }

 private:
  double backlash_[3];         // [rad, m, m] drive.backlash
  double filter_time_ = 0.03;  // [s]
  PoseFusion ekf_;
  kinematics::Q q0_ = kinematics::Q::Zero();
  JointReading last_;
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

  JointCommand step(const JointReference& reference, const StateEstimator& estimate);

 private:
  Eigen::Vector3d arm_for(const Eigen::Vector3d& nozzle, const Eigen::Vector3d& pose,
                          double rot_near) const;
  Geometry g_;
  JointLimits limits_;
  Eigen::Vector3d arm_rates_ = Eigen::Vector3d::Zero();  // the arm reference's last rates
  bool started_ = false;
  ArmDynamics dynamics_;
  PlatformTracking platform_;
  ArmNmpc nmpc_;
  ArmPi pi_;
  int law_;
  bool thesis_;
  double period_;
};

}  // namespace mmprint::control
