// The arm's Newton–Euler model (eq. 27) against a closed-form Lagrangian of this three-joint
// arm, the structural properties of B and C, and energy conservation without forces.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "mmprint/kinematics/newton_euler.hpp"
#include "mmprint/kinematics/robot_model.hpp"

using namespace mmprint;
using namespace mmprint::kinematics;

namespace {

constexpr double kG = 9.81;

Config test_config() {
  Config c = default_config();
  c.dynamics.r_com = 0.04;  // off the nozzle axis, so that every term shows
  return c;
}

Eigen::Vector3d random_q(std::mt19937& rng) {
  std::uniform_real_distribution<double> rot(-1.5, 1.5), z(0, 0.15), r(0.05, 0.3);
  return {rot(rng), z(rng), r(rng)};
}

}  // namespace

TEST(Dynamics, ArmBaseFrameIsVerticalOnTheLevelPlatform) {
  // Rows 1–8 of Table 1 end in the arm's base frame: its z axis must point up for any
  // platform pose, which arm_dynamics() assumes when it puts gravity along −z.
  const RobotModel model(default_config().geometry);
  const DhChain full = model.dh_chain();
  DhChain base;
  for (int i = 0; i < 8; ++i) base.add(full.rows()[i]);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 50; ++k) {
    Q q;
    q << u(rng), u(rng), u(rng), 0, 0, 0;
    EXPECT_LT((base.forward(q).linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  }
}

TEST(Dynamics, MatchesTheClosedFormLagrangian) {
  const Config c = test_config();
  const NewtonEuler arm = arm_dynamics(c);
  const ArmDynamics& m = c.dynamics;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> v(-1, 1);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q = random_q(rng);
    const Eigen::Vector3d qd(v(rng), 0.1 * v(rng), 0.1 * v(rng));
    // L = ½(I1 + I3 + m3ρ²)θ'² + ½(m2 + m3)z'² + ½m3 r'² − (m2 + m3)g z,  ρ = r − r_com
    const double rho = q[2] - m.r_com;
    Eigen::Matrix3d b = Eigen::Matrix3d::Zero();
    b(0, 0) = m.rot_inertia + m.r_inertia + m.r_mass * rho * rho;
    b(1, 1) = m.z_mass + m.r_mass;
    b(2, 2) = m.r_mass;
    const Eigen::Vector3d cqd(2 * m.r_mass * rho * qd[2] * qd[0], 0,
                              -m.r_mass * rho * qd[0] * qd[0]);
    const Eigen::Vector3d g(0, (m.z_mass + m.r_mass) * kG, 0);
    worst = std::max({worst, (arm.mass_matrix(q) - b).cwiseAbs().maxCoeff(),
                      (arm.coriolis(q, qd) - cqd).cwiseAbs().maxCoeff(),
                      (arm.gravity(q) - g).cwiseAbs().maxCoeff()});
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Dynamics, MassMatrixSymmetricPositiveDefinite) {
  const NewtonEuler arm = arm_dynamics(test_config());
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    const Eigen::MatrixXd b = arm.mass_matrix(random_q(rng));
    EXPECT_LT((b - b.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(b);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0);
  }
}

TEST(Dynamics, BdotMinusTwoCIsSkewAndCMatchesNewtonEuler) {
  const NewtonEuler arm = arm_dynamics(test_config());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> v(-1, 1);
  double skew = 0, consistent = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random_q(rng);
    const Eigen::VectorXd qd = Eigen::Vector3d(v(rng), 0.1 * v(rng), 0.1 * v(rng));
    const double h = 1e-6;
    const Eigen::MatrixXd bdot =
        (arm.mass_matrix(q + h * qd) - arm.mass_matrix(q - h * qd)) / (2 * h);
    const Eigen::MatrixXd c = arm.coriolis_matrix(q, qd);
    const Eigen::MatrixXd n = bdot - 2 * c;
    skew = std::max(skew, (n + n.transpose()).cwiseAbs().maxCoeff());
    // The Christoffel C, from B alone, gives the velocity terms the recursion computes.
    consistent = std::max(consistent, (c * qd - arm.coriolis(q, qd)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(skew, 1e-8);
  EXPECT_LT(consistent, 1e-8);
}

TEST(Dynamics, EnergyIsConservedWithoutForces) {
  const NewtonEuler arm = arm_dynamics(test_config());
  // q'' = B⁻¹(−C·q' − g), integrated with RK4: the arm spins and falls freely.
  const auto accel = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    return Eigen::VectorXd(arm.mass_matrix(q).ldlt().solve(-arm.coriolis(q, qd) - arm.gravity(q)));
  };
  const auto energy = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    return 0.5 * qd.dot(arm.mass_matrix(q) * qd) + arm.potential_energy(q);
  };
  Eigen::VectorXd q = Eigen::Vector3d(0.1, 0.1, 0.2), qd = Eigen::Vector3d(2.0, 0.3, 0.4);
  const double e0 = energy(q, qd);
  const double dt = 1e-3;
  double drift = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd k1q = qd, k1v = accel(q, qd);
    const Eigen::VectorXd k2q = qd + 0.5 * dt * k1v, k2v = accel(q + 0.5 * dt * k1q, k2q);
    const Eigen::VectorXd k3q = qd + 0.5 * dt * k2v, k3v = accel(q + 0.5 * dt * k2q, k3q);
    const Eigen::VectorXd k4q = qd + dt * k3v, k4v = accel(q + dt * k3q, k4q);
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    drift = std::max(drift, std::abs(energy(q, qd) - e0));
  }
  // The arm flew outward (r grows as it spins) and fell: energy moved between the terms.
  EXPECT_GT(q[2], 0.3);
  EXPECT_LT(drift, 1e-9 * std::max(1.0, std::abs(e0)));
  std::printf("unforced 2 s: energy %.9f J, worst drift %.3g J\n", e0, drift);
}
