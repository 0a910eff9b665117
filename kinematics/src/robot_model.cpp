#include "mmprint/kinematics/robot_model.hpp"

#include <numbers>
#include <cmath>

namespace mmprint::kinematics {

namespace {
constexpr double kPi = std::numbers::pi;
}

RobotModel::RobotModel(const Geometry& geometry)
    : g_(geometry), sin_alpha_(std::sin(geometry.alpha)), cos_alpha_(std::cos(geometry.alpha)) {}

Eigen::Vector3d RobotModel::nozzle(const Q& q) const {
  const double base = q[kThetaQ] - g_.alpha;
  const double arm = q[kThetaQ] + q[kRotQ];
  return {q[kXq] + g_.dbase * std::sin(base) + q[kRq] * std::sin(arm),
          q[kYq] - g_.dbase * std::cos(base) - q[kRq] * std::cos(arm), q[kZq] + g_.hplat - g_.ee};
}

Zeta RobotModel::task(const Q& q) const {
  Zeta z;
  z.head<3>() = nozzle(q);
  z[3] = -kPi + q[kThetaQ] + q[kRotQ];
  return z;
}

Jacobian RobotModel::jacobian(const Q& q) const {
  const double base = q[kThetaQ] - g_.alpha;
  const double arm = q[kThetaQ] + q[kRotQ];
  const double sa = std::sin(arm), ca = std::cos(arm);
  const double r = q[kRq];
  Jacobian j = Jacobian::Zero();
  j(0, kXq) = 1;
  j(0, kThetaQ) = g_.dbase * std::cos(base) + r * ca;
  j(0, kRotQ) = r * ca;
  j(0, kRq) = sa;
  j(1, kYq) = 1;
  j(1, kThetaQ) = g_.dbase * std::sin(base) + r * sa;
  j(1, kRotQ) = r * sa;
  j(1, kRq) = -ca;
  j(2, kZq) = 1;
  j(3, kThetaQ) = 1;
  j(3, kRotQ) = 1;
  return j;
}

SMatrix RobotModel::s_matrix(const Q& q) {
  SMatrix s = SMatrix::Zero();
  s(kXq, kV) = std::cos(q[kThetaQ]);
  s(kYq, kV) = std::sin(q[kThetaQ]);
  s(kThetaQ, kOmega) = 1;
  s(kRotQ, kRotDot) = 1;
  s(kZq, kZDot) = 1;
  s(kRq, kRDot) = 1;
  return s;
}

JacobianQv RobotModel::jacobian_qv(const Q& q) const {
  // One formula for both: the tests check it against J·S and against finite differences.
  Zeta x;
  JacobianQv jq;
  task_and_jacobian_qv(q, x, jq);
  return jq;
}

void RobotModel::task_and_jacobian_qv(const Q& q, const Heading& h, Zeta& x,
                                      JacobianQv& jq) const {
  const double arm = q[kThetaQ] + q[kRotQ];
  const double sa = std::sin(arm), ca = std::cos(arm);
  const double st = h.s, ct = h.c;
  // The base's angle θ_q − α by the difference formulas: α is constant.
  const double sb = st * cos_alpha_ - ct * sin_alpha_, cb = ct * cos_alpha_ + st * sin_alpha_;
  const double r = q[kRq];
  x << q[kXq] + g_.dbase * sb + r * sa, q[kYq] - g_.dbase * cb - r * ca, q[kZq] + g_.hplat - g_.ee,
      -kPi + arm;
  // Columns v, ω, rot_q', z_q', r_q' (the same as jacobian_qv()).
  jq << ct, g_.dbase * cb + r * ca, r * ca, 0, sa,  //
      st, g_.dbase * sb + r * sa, r * sa, 0, -ca,   //
      0, 0, 0, 1, 0,                                //
      0, 1, 1, 0, 0;
}

DhChain RobotModel::dh_chain() const {
  constexpr double h = kPi / 2;
  DhChain c;
  c.add({0, 0, 0, -h});                                     // 1
  c.add({0, -h, 0, -h, DhJoint::prismatic, kYq});           // 2: d = y_q
  c.add({0, -h, 0, -h, DhJoint::prismatic, kXq});           // 3: d = x_q
  c.add({0, -h, 0, 0});                                     // 4
  c.add({g_.hplat, 0, 0, 0});                               // 5
  c.add({0, -g_.alpha, 0, h, DhJoint::revolute, kThetaQ});  // 6: θ = θ_q − α
  c.add({g_.dbase, 0, 0, -h});                              // 7
  c.add({0, -kPi + g_.alpha, 0, 0});                        // 8
  c.add({0, 0, 0, 0, DhJoint::revolute, kRotQ});            // 9: θ = rot_q
  c.add({0, 0, 0, -h, DhJoint::prismatic, kZq});            // 10: d = z_q
  c.add({0, 0, 0, -h, DhJoint::prismatic, kRq});            // 11: d = r_q
  c.add({g_.ee, 0, 0, 0});                                  // 12
  return c;
}

}  // namespace mmprint::kinematics
