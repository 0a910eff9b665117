#include "mmprint/control/arm_loads.hpp"

namespace mmprint::control {

Eigen::Vector3d arm_loads(const ArmDynamics& m, const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                          const Eigen::Vector3d& qdd) {
  constexpr double g = 9.81;
  const double rho = q[2] - m.r_com;
  return {(m.rot_inertia + m.r_inertia + m.r_mass * rho * rho) * qdd[0] +
              2 * m.r_mass * rho * qd[2] * qd[0],
          (m.z_mass + m.r_mass) * (qdd[1] + g), m.r_mass * (qdd[2] - rho * qd[0] * qd[0])};
}

}  // namespace mmprint::control
