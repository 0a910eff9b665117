// The feed-forward of a whole-robot motion: a planned nozzle position each control period in,
// the commanded generalised coordinates q_d, quasi-velocities η_d and the arm's loads out.
//
// Each period k: the platform guide sets the platform's preferred motion, the closed-loop IK
// (kinematics/dls_ik.hpp) turns the nozzle's velocity over the period — the secant
// (x_d(t_{k+1}) − x_d(t_k))/T, exact for straight motion — plus K_P times the error into η_k,
// the arm's loads at that motion come from arm_loads.hpp (η_k and its change over the period),
// and q_{k+1} is q_k moved by η_k over one period (the exact unicycle arc).
#pragma once

#include <limits>

#include "mmprint/core/joint_space.hpp"
#include "mmprint/kinematics/platform_guide.hpp"

namespace mmprint::control {

struct FeedforwardStep {
  kinematics::Q q;         // at the start of the period (what the row shows)
  Eigen::Vector3d nozzle;  // FK(q)
  JointCommand command;    // η over the period, and the arm's loads for it
  kinematics::IkResult ik;
};

class Feedforward {
 public:
  // Starts at the configuration's initial pose and arm posture.
  explicit Feedforward(const Config& config) : Feedforward(config, false) {}
  // thesis_method: the thesis' split as published — eq. 12 with a constant damping, no null
  // space, no weights, no platform guide (for comparison with mmprint's).
  Feedforward(const Config& config, bool thesis_method);

  // One period: the nozzle should be at x_d now and at x_d_next one period later.
  const FeedforwardStep& step(const Eigen::Vector3d& x_d, const Eigen::Vector3d& x_d_next);

  const kinematics::Q& q() const { return q_; }  // now (after the last step)
  Eigen::Vector3d nozzle() const { return model_.nozzle(q_); }
  // [m] the platform guide's leash point: it moves only when the nozzle pulls it, beyond the
  // arm's reach from where the platform stands (control.ik.leash).
  Eigen::Vector2d leash_point() const { return guide_.leash_point(); }
  const kinematics::RobotModel& model() const { return model_; }
  double period() const { return period_; }

  static kinematics::Q initial_q(const Config& config);

 private:
  kinematics::RobotModel model_;
  kinematics::IkOptions options_;
  kinematics::DlsIk ik_;
  kinematics::PlatformGuide guide_;
  ArmDynamics dynamics_;
  double period_;
  kinematics::Q q_;
  kinematics::Eta eta_ = kinematics::Eta::Zero();
  kinematics::Heading heading_;  // of θ_q = heading_theta_ (recomputed when the platform turns)
  double heading_theta_ = std::numeric_limits<double>::quiet_NaN();
  FeedforwardStep out_{};
  bool thesis_ = false;
};

}  // namespace mmprint::control
