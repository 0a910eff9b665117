// The loads of the arm's joints for its motion (platform at rest), in closed form from the
// same bodies as kinematics::arm_dynamics — the column (mass on the axis, inertia I_col), the
// vertical carriage (on the axis), the horizontal arm (mass m_r with its centre at
// ρ = r_q − r_com from the axis, inertia I_r about the vertical through it):
//   τ_rot = (I_col + I_r + m_r·ρ²)·rot'' + 2·m_r·ρ·r'·rot'
//   F_z   = (m_z + m_r)·(z'' + g)
//   F_r   = m_r·(r'' − ρ·rot'²)
// Checked against the recursive Newton–Euler (tests/test_arm_loads.cpp).
#pragma once

#include <Eigen/Core>

#include "mmprint/core/config.hpp"

namespace mmprint::control {

// q, qd, qdd: [rot_q, z_q, r_q] and their rates; [N·m, N, N].
Eigen::Vector3d arm_loads(const ArmDynamics& dynamics, const Eigen::Vector3d& q,
                          const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd);

}  // namespace mmprint::control
