#include "mmprint/control/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mmprint/control/arm_loads.hpp"

namespace mmprint::control {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
}  // namespace

StateEstimator::StateEstimator(const Config& c)
    : ekf_(c.platform.track_width, c.control.odometry.wheel_noise,
           kTwoPi * c.platform.wheel_radius / c.motor.encoder_counts, 2.0,
           Eigen::Vector2d(c.control.odometry.drift_noise[0], c.control.odometry.drift_noise[1]),
           c.control.odometry.relocalise_after) {
  for (int j = 0; j < 3; ++j) backlash_[j] = c.drive.backlash[j];
}

void StateEstimator::reset(const kinematics::Q& q0, const JointReading& r) {
  q0_ = q0;
  last_ = r;
  ekf_.reset(r.time, q0.head<3>());
  arm_ = q0.tail<3>();
  arm_rates_.setZero();
}

void StateEstimator::update(const JointReading& r) {
  const double dt = r.time - last_.time;
  if (!(dt > 0)) return;
  ekf_.predict(r.time, r.wheel[0] - last_.wheel[0], r.wheel[1] - last_.wheel[1]);
  Eigen::Vector3d arm;
  for (int j = 0; j < 3; ++j) {
    const double pushed = q0_[3 + j] + r.arm[j];
    arm[j] = std::clamp(arm_[j], pushed - backlash_[j], pushed);  // through the gap
  }
  const double a = dt / (filter_time_ + dt);
  arm_rates_ += a * ((arm - arm_) / dt - arm_rates_);
  arm_ = arm;
  last_ = r;
}

PoseFusion::Outcome StateEstimator::vision(const TimedPose& m) {
  return ekf_.correct(m.time, m.pose, m.covariance);
}

kinematics::Q StateEstimator::q() const {
  kinematics::Q q;
  q << ekf_.pose(), arm_;
  return q;
}

Controller::Controller(const Config& c, bool thesis_method)
    : g_(c.geometry),
      limits_(c.limits),
      dynamics_(c.dynamics),
      platform_(thesis_method ? PlatformTracking(PlatformTracking::Law::thesis, c.control.platform)
                              : PlatformTracking::from_config(c)),
      nmpc_(ArmNmpc::from_config(c)),
      pi_(ArmPi::from_config(c)),
      law_(thesis_method ? 0 : c.control.arm.law),
      thesis_(thesis_method),
      period_(1.0 / c.control.rate_hz) {}

Eigen::Vector3d Controller::arm_for(const Eigen::Vector3d& n, const Eigen::Vector3d& pose,
                                    double rot_near) const {
  const double base = pose[2] - g_.alpha;
  const double dx = n.x() - (pose[0] + g_.dbase * std::sin(base));
  const double dy = n.y() - (pose[1] - g_.dbase * std::cos(base));
  // x = b_x + r·sin(θ + rot), y = b_y − r·cos(θ + rot): the bearing θ + rot = atan2(dx, −dy).
  const double bearing = std::atan2(dx, -dy);
  const double rot = rot_near + std::remainder(bearing - pose[2] - rot_near, kTwoPi);
  return {std::clamp(rot, limits_.rot_q[0], limits_.rot_q[1]),
          std::clamp(n.z() - g_.hplat + g_.ee, limits_.z_q[0], limits_.z_q[1]),
          std::clamp(std::hypot(dx, dy), limits_.r_q[0], limits_.r_q[1])};
}

JointCommand Controller::step(const JointReference& ref, const StateEstimator& est) {
  const kinematics::Q q = est.q();
  PlatformReference pr;
  pr.pose = ref.q.head<3>();
  pr.v = ref.eta[kinematics::kV];
  pr.omega = ref.eta[kinematics::kOmega];
  const PlatformCommand pc = platform_.command(q.head<3>(), pr);

  ArmState s;
  s.q = q.tail<3>();
  s.qd = est.arm_rates();
  ArmReference ar;
  if (thesis_) {  // the thesis: the planned joints
    ar.q = ref.q.tail<3>();
    ar.qd = ref.eta.tail<3>();
    ar.qdd = (ref.eta.tail<3>() - ref.eta_previous.tail<3>()) / period_;
  } else {  // the joints that reach x_d from the estimated platform
    const Eigen::Vector3d pose = q.head<3>();
    // The platform one period on at the plan's v, ω (along the mean heading: the chord's
    // shortening, ω·T²/2 of a turn, is far below an encoder count).
    const double v = ref.eta[kinematics::kV], w = ref.eta[kinematics::kOmega];
    const auto one_on = [&](const Eigen::Vector3d& p) {
      const double mean = p[2] + 0.5 * w * period_;
      return Eigen::Vector3d(p[0] + v * period_ * std::cos(mean),
                             p[1] + v * period_ * std::sin(mean), p[2] + w * period_);
    };
    const Eigen::Vector3d ahead = one_on(pose), ahead2 = one_on(ahead);
    ar.q = arm_for(ref.nozzle, pose, ref.q[kinematics::kRotQ]);
    const Eigen::Vector3d next = arm_for(ref.nozzle_next, ahead, ar.q[0]);
    const Eigen::Vector3d after = arm_for(ref.nozzle_ahead, ahead2, next[0]);
    ar.qd = (after - next) / period_;  // one period ahead
    ar.qdd = started_ ? Eigen::Vector3d((ar.qd - arm_rates_) / period_) : Eigen::Vector3d::Zero();
    arm_rates_ = ar.qd;
    started_ = true;
  }

  JointCommand out;
  if (thesis_) {
    // As published: the planned rates, and the NMPC's torques for eq. 37.
    out.eta << pc.v, pc.omega, ar.qd;
    out.loads = nmpc_.torques(s, ar);
    return out;
  }
  Eigen::Vector3d rates;
  if (law_ == 0) {
    const Eigen::Vector3d tau = nmpc_.torques(s, ar);
    const ArmModel m = ArmModel::at(dynamics_, s);
    const Eigen::Vector3d a = (tau - m.bias).cwiseQuotient(m.mass);  // the law's acceleration
    rates = ar.qd + period_ * (a - ar.qdd);
  } else {
    rates = pi_.rates(s, ar);
  }
  // Within the joints' velocity limits; a clamped joint does not integrate its error on
  // (anti-windup: the integral would only grow while the motor cannot do more).
  const double vmax[3] = {limits_.velocity.rot_dot, limits_.velocity.z_dot, limits_.velocity.r_dot};
  Eigen::Array3d clamped = Eigen::Array3d::Zero();
  for (int j = 0; j < 3; ++j) {
    const double r = std::clamp(rates[j], -vmax[j], vmax[j]);
    if (r != rates[j]) clamped[j] = 1;
    rates[j] = r;
  }
  if (clamped.any()) (law_ == 0 ? nmpc_.unwind(clamped) : pi_.unwind(clamped));
  out.eta << std::clamp(pc.v, -limits_.velocity.v, limits_.velocity.v),
      std::clamp(pc.omega, -limits_.velocity.omega, limits_.velocity.omega), rates;
  // The loads at the commanded motion (gravity on the vertical screw, the arm's inertia).
  out.loads = arm_loads(dynamics_, s.q, rates, ar.qdd);
  return out;
}

}  // namespace mmprint::control
