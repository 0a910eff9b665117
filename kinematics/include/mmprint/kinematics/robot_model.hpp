// The thesis robot (sections 2.1–2.3): a differential-drive platform carrying a revolute joint
// and two leadscrews, the nozzle at the tip.
//
//   q   = [x_q, y_q, θ_q, rot_q, z_q, r_q]   generalised coordinates
//   η   = [v, ω, rot_q', z_q', r_q']         quasi-velocities, q' = S(q) η (eq. 7–8; eq. 8's dots are
//                                            velocities, not accelerations)
//   ζ   = [x, y, z, yaw]                     nozzle position and yaw (the task)
//
// Forward kinematics in closed form, matching the DH table (Table 1) — not eq. 4, whose z has
// the wrong sign of ee (the last frame's z points down, so ee lowers the nozzle; the product of
// the table's rows says so, tests/test_kinematics.cpp):
//   x = x_q + dbase·sin(θ_q − α) + r_q·sin(θ_q + rot_q)
//   y = y_q − dbase·cos(θ_q − α) − r_q·cos(θ_q + rot_q)
//   z = z_q + hplat − ee
//   yaw = −π + θ_q + rot_q
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "mmprint/core/config.hpp"
#include "mmprint/kinematics/dh_chain.hpp"

namespace mmprint::kinematics {

using Q = Eigen::Matrix<double, 6, 1>;
using Eta = Eigen::Matrix<double, 5, 1>;
using Zeta = Eigen::Matrix<double, 4, 1>;
using Jacobian = Eigen::Matrix<double, 4, 6>;    // ∂ζ/∂q
using SMatrix = Eigen::Matrix<double, 6, 5>;     // S(q)
using JacobianQv = Eigen::Matrix<double, 4, 5>;  // ∂ζ/∂η = J·S (eq. 9)

// Indices into q and η.
enum QIndex : int { kXq = 0, kYq, kThetaQ, kRotQ, kZq, kRq };
enum EtaIndex : int { kV = 0, kOmega, kRotDot, kZDot, kRDot };

// cos θ_q and sin θ_q: computed once per control period and shared by the steps that need
// them (the platform guide, the IK, the integration), as pinocchio keeps a Data beside its Model.
struct Heading {
  double c = 1, s = 0;
  static Heading of(const Q& q) { return {std::cos(q[kThetaQ]), std::sin(q[kThetaQ])}; }
};

class RobotModel {
 public:
  explicit RobotModel(const Geometry& geometry);

  const Geometry& geometry() const { return g_; }

  Eigen::Vector3d nozzle(const Q& q) const;  // [m] world, closed form
  Zeta task(const Q& q) const;               // [x, y, z, yaw]
  Jacobian jacobian(const Q& q) const;       // eq. 5 from the closed form
  static SMatrix s_matrix(const Q& q);       // eq. 8
  JacobianQv jacobian_qv(const Q& q) const;  // eq. 9 in closed form (not the J·S product)
  // task() and jacobian_qv() together, sharing their sines and cosines (the IK's hot path).
  void task_and_jacobian_qv(const Q& q, Zeta& task, JacobianQv& jqv) const {
    task_and_jacobian_qv(q, Heading::of(q), task, jqv);
  }
  // The same with θ_q's cosine and sine given (h = Heading::of(q)).
  void task_and_jacobian_qv(const Q& q, const Heading& h, Zeta& task, JacobianQv& jqv) const;

  // The 12-row chain of Table 1 (coordinates in q order); its forward() is T_world_nozzle.
  DhChain dh_chain() const;

 private:
  Geometry g_;
  double sin_alpha_, cos_alpha_;  // of the base offset angle α
};

}  // namespace mmprint::kinematics
