// Recursive Newton–Euler inverse dynamics (Luh, Walker & Paul 1980) over a DH chain, and the
// thesis arm's dynamic model of eq. 27:  B(q)·q'' + C(q, q')·q' + g(q) = τ.
//
// Forward recursion (base → tip, vectors in the base frame): angular velocity and
// acceleration, linear acceleration of each frame origin and centre of mass; gravity enters as
// an upward acceleration of the base. Backward recursion (tip → base): force and moment on each
// link; τ_i is the moment (revolute) or force (prismatic) along joint i's axis z_{i−1}.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/kinematics/dh_chain.hpp"

namespace mmprint::kinematics {

// The rigid body carried by one row's frame (zero mass for a row that only moves frames).
struct LinkInertia {
  double mass = 0;                                    // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // [m] in the row's frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // [kg·m²] about the COM, row's frame
};

class NewtonEuler {
 public:
  // links: one per row of the chain; gravity: [m/s²] in the chain's base frame.
  NewtonEuler(DhChain chain, std::vector<LinkInertia> links, const Eigen::Vector3d& gravity);

  int coordinates() const { return chain_.coordinates(); }

  // τ for the given positions, velocities and accelerations (all of size coordinates()).
  Eigen::VectorXd torques(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                          const Eigen::VectorXd& qdd, bool with_gravity = true) const;

  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) const;                          // B(q)
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;  // C·q'
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) const;                              // g(q)
  // C(q, q') from the Christoffel symbols of B (central differences of B): the factorisation
  // for which B' − 2C is skew-symmetric.
  Eigen::MatrixXd coriolis_matrix(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  // Potential energy Σ −m_i·g·c_i [J] (zero at the base origin).
  double potential_energy(const Eigen::VectorXd& q) const;

 private:
  DhChain chain_;
  std::vector<LinkInertia> links_;
  Eigen::Vector3d gravity_;
};

// The thesis arm (Table 1 rows 9–12: rot_q, z_q, r_q) on a platform at rest, with the masses of
// the configuration: q = [rot_q, z_q, r_q].
NewtonEuler arm_dynamics(const Config& config);

}  // namespace mmprint::kinematics
