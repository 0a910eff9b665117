#include "mmprint/control/arm_control.hpp"

#include "mmprint/control/arm_loads.hpp"

namespace mmprint::control {

ArmModel ArmModel::at(const ArmDynamics& d, const ArmState& s) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  ArmModel m;
  m.bias = arm_loads(d, s.q, s.qd, zero);
  const Eigen::Vector3d g = arm_loads(d, s.q, zero, zero);
  for (int j = 0; j < 3; ++j)  // B is diagonal: one unit acceleration per joint
    m.mass[j] = arm_loads(d, s.q, zero, Eigen::Vector3d::Unit(j))[j] - g[j];
  return m;
}

ArmNmpc::ArmNmpc(const ArmDynamics& dynamics, double tau, double observer_rate, double period)
    : m_(dynamics),
      k1_(10.0 / (3.0 * tau * tau)),
      k2_(5.0 / (2.0 * tau)),
      rate_(observer_rate),
      period_(period) {}

ArmNmpc ArmNmpc::from_config(const Config& c) {
  return ArmNmpc(c.dynamics, c.control.arm.prediction_time, c.control.arm.observer_rate,
                 1.0 / c.control.rate_hz);
}

Eigen::Vector3d ArmNmpc::torques(const ArmState& s, const ArmReference& r) {
  const Eigen::Vector3d e = s.q - r.q, ed = s.qd - r.qd;  // e_Y = Y − Y_d (eq. 29)
  last_ = period_ * e;
  integral_ += last_;
  const ArmModel m = ArmModel::at(m_, s);
  const Eigen::Vector3d delta = rate_ * m.mass.cwiseProduct(ed + k2_ * e + k1_ * integral_);  // eq. 32
  return m.mass.cwiseProduct(r.qdd - k1_ * e - k2_ * ed) + m.bias - delta;  // eq. 31
}

ArmPi ArmPi::from_config(const Config& c) {
  return ArmPi(c.control.arm.kp, c.control.arm.ki, 1.0 / c.control.rate_hz);
}

Eigen::Vector3d ArmPi::rates(const ArmState& s, const ArmReference& r) {
  const Eigen::Vector3d e = r.q - s.q;
  last_ = period_ * e;
  integral_ += last_;
  return r.qd + kp_ * e + ki_ * integral_;
}

}  // namespace mmprint::control
