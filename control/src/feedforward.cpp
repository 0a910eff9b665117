#include "mmprint/control/feedforward.hpp"

namespace mmprint::control {

using namespace kinematics;

Q Feedforward::initial_q(const Config& c) {
  Q q;
  q << c.platform.initial_pose[0], c.platform.initial_pose[1], c.platform.initial_pose[2],
      c.platform.initial_arm[0], c.platform.initial_arm[1], c.platform.initial_arm[2];
  return q;
}

Feedforward::Feedforward(const Config& c)
    : model_(c.geometry),
      options_(IkOptions::from_config(c)),
      ik_(model_, options_),
      guide_(model_, options_, GuideOptions::from_config(c)),
      motors_(c),
      period_(1.0 / c.control.rate_hz),
      q_(initial_q(c)) {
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
  guide_.update(q_, in.x_desired, in);
  FeedforwardStep& o = out_;
  ik_.step(in, o.ik);
  o.q = q_;
  o.nozzle = o.ik.position;  // FK(q), from the IK's own evaluation
  o.eta = o.ik.eta;
  o.beta_clamped = 0;
  o.beta = motors_.betas_for_motion(q_, o.eta, eta_, period_, &o.beta_clamped);
  q_ = ik_.integrate(q_, *in.heading, o.eta);
  eta_ = o.eta;
  return o;
}

}  // namespace mmprint::control
