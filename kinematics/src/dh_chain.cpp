#include "mmprint/kinematics/dh_chain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mmprint::kinematics {

void DhChain::add(const DhRow& row) {
  if (row.joint != DhJoint::fixed && row.q < 0)
    throw std::invalid_argument("DhChain::add: a joint row needs a coordinate index");
  rows_.push_back(row);
  coordinates_ = std::max(coordinates_, row.q + 1);
}

Eigen::Isometry3d DhChain::row_transform(double d, double theta, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Isometry3d t;
  t.matrix() << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,            //
      0, sa, ca, d,                             //
      0, 0, 0, 1;
  return t;
}

Eigen::Isometry3d DhChain::forward(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() < coordinates_) throw std::invalid_argument("DhChain::forward: q is too short");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const DhRow& r : rows_) {
    double d = r.d, theta = r.theta;
    if (r.joint == DhJoint::revolute) theta += q[r.q];
    if (r.joint == DhJoint::prismatic) d += q[r.q];
    t = t * row_transform(d, theta, r.a, r.alpha);
  }
  return t;
}

}  // namespace mmprint::kinematics
