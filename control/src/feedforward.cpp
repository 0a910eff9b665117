#include "mmprint/control/feedforward.hpp"

#include "mmprint/control/arm_loads.hpp"

namespace mmprint::control {

using namespace kinematics;

Q Feedforward::initial_q(const Config& c) {
  Q q;
  q << c.platform.initial_pose[0], c.platform.initial_pose[1], c.platform.initial_pose[2],
      c.platform.initial_arm[0], c.platform.initial_arm[1], c.platform.initial_arm[2];
  return q;
}

namespace {
// The thesis' eq. 12: J⁺ with a constant damping k, nothing in the null space, every
// quasi-velocity weighted alike. The thesis gives no value for k: 0.01, small against the
// Jacobian's singular values away from r_q = 0 (0.05 … 1).
IkOptions options_for(const Config& c, bool thesis) {
  IkOptions o = IkOptions::from_config(c);
  if (thesis) {
    o.constant_damping = 0.01;
    o.weights = Eta::Ones();
    o.posture_gain = 0;
  }
  return o;
}
}  // namespace

Feedforward::Feedforward(const Config& c, bool thesis_method)
    : model_(c.geometry),
      options_(options_for(c, thesis_method)),
      ik_(model_, options_),
      guide_(model_, options_, GuideOptions::from_config(c)),
      dynamics_(c.dynamics),
      period_(1.0 / c.control.rate_hz),
      q_(initial_q(c)),
      thesis_(thesis_method) {
  guide_.reset(q_);
}

const FeedforwardStep& Feedforward::step(const Eigen::Vector3d& x_d,
                                         const Eigen::Vector3d& x_d_next) {
  IkInput in;
  in.q = q_;
  if (q_[kThetaQ] != heading_theta_) {
    heading_theta_ = q_[kThetaQ];
    heading_ = Heading::of(q_);
  }
  in.heading = heading_;
  in.eta_previous = eta_;
  in.x_desired << x_d, 0;
  in.xdot_desired << (x_d_next - x_d) / period_, 0;
  if (!thesis_) guide_.update(q_, in.x_desired, in);  // the thesis has no preferred motion
  FeedforwardStep& o = out_;
  ik_.step(in, o.ik);
  o.q = q_;
  o.nozzle = o.ik.position;  // FK(q), from the IK's own evaluation
  const Eta& eta = o.ik.eta;
  o.command.eta = eta;
  o.command.loads = arm_loads(dynamics_, q_.tail<3>(), eta.tail<3>(),
                              (eta.tail<3>() - eta_.tail<3>()) * (1 / period_));
  q_ = ik_.integrate(q_, *in.heading, eta);
  eta_ = eta;
  return o;
}

}  // namespace mmprint::control
