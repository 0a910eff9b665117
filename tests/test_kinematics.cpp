// The robot model against independent references: the DH product of Table 1, central
// differences of the forward kinematics, and the nonholonomic constraint (eq. 6).
#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mmprint/kinematics/robot_model.hpp"

using namespace mmprint;
using namespace mmprint::kinematics;

namespace {

constexpr double kPi = std::numbers::pi;

Q random_q(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-kPi, kPi), len(0.0, 0.4);
  Q q;
  q << pos(rng), pos(rng), ang(rng), ang(rng), len(rng), len(rng);
  return q;
}

Geometry random_geometry(std::mt19937& rng) {
  std::uniform_real_distribution<double> len(0.0, 0.3), ang(-kPi, kPi);
  return Geometry{len(rng), len(rng), ang(rng), len(rng)};
}

}  // namespace

TEST(RobotModel, DhTableAgreesWithTheClosedForm) {
  std::mt19937 rng(20170601);
  double worst = 0, worst_axis = 0;
  for (int i = 0; i < 2000; ++i) {
    const RobotModel model(i == 0 ? default_config().geometry : random_geometry(rng));
    const Q q = random_q(rng);
    const Eigen::Isometry3d t = model.dh_chain().forward(q);
    worst = std::max(worst, (t.translation() - model.nozzle(q)).norm());
    // The nozzle points down and its yaw is −π + θ_q + rot_q: R = Rz(yaw)·Rx(π) (ZYX Euler
    // angles e1 = yaw, e2 = 0, e3 = π).
    const double yaw = model.task(q)[3];
    const Eigen::Matrix3d expected = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    worst_axis = std::max(worst_axis, (t.linear() - expected).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_axis, 1e-12);
  std::printf("DH vs closed form over 2000 seeded q: position %.3g m, rotation %.3g\n", worst,
              worst_axis);
}

TEST(RobotModel, ClosedFormAtKnownPoses) {
  const Geometry g{0.15, 0.10, 0.0, 0.15};
  const RobotModel m(g);
  Q q = Q::Zero();
  q[kRq] = 0.2;
  // θ_q = rot_q = 0: base beside the wheel axis at −Y, the arm along −Y (across X).
  EXPECT_TRUE(m.nozzle(q).isApprox(Eigen::Vector3d(0, -0.3, 0), 1e-15));
  q[kRotQ] = kPi / 2;  // the arm turned to point forward (+X)
  EXPECT_NEAR(m.nozzle(q).x(), 0.2, 1e-15);
  EXPECT_NEAR(m.nozzle(q).y(), -0.1, 1e-15);
  q[kZq] = 0.05;
  EXPECT_NEAR(m.nozzle(q).z(), 0.05, 1e-15);  // z_q + hplat − ee
}

TEST(RobotModel, JacobianColumnsMatchCentralDifferences) {
  std::mt19937 rng(7);
  const double h = 1e-6;
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    const RobotModel model(random_geometry(rng));
    const Q q = random_q(rng);
    const Jacobian j = model.jacobian(q);
    for (int k = 0; k < 6; ++k) {
      Q a = q, b = q;
      a[k] += h;
      b[k] -= h;
      const Zeta fd = (model.task(a) - model.task(b)) / (2 * h);
      worst = std::max(worst, (fd - j.col(k)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(RobotModel, QuasiVelocityJacobian) {
  std::mt19937 rng(11);
  const double h = 1e-6;
  double worst_product = 0, worst_fd = 0, worst_sideways = 0;
  for (int i = 0; i < 500; ++i) {
    const RobotModel model(random_geometry(rng));
    const Q q = random_q(rng);
    const JacobianQv jq = model.jacobian_qv(q);
    worst_product = std::max(
        worst_product, (jq - model.jacobian(q) * RobotModel::s_matrix(q)).cwiseAbs().maxCoeff());
    for (int k = 0; k < 5; ++k) {
      // Moving along one quasi-velocity: q(t) = q + S(q)·e_k·t, to first order.
      const Q dq = RobotModel::s_matrix(q).col(k);
      const Zeta fd = (model.task(q + h * dq) - model.task(q - h * dq)) / (2 * h);
      worst_fd = std::max(worst_fd, (fd - jq.col(k)).cwiseAbs().maxCoeff());
      // eq. 6: ẋ_q sin θ_q − ẏ_q cos θ_q = 0 for every η.
      worst_sideways = std::max(worst_sideways, std::abs(dq[kXq] * std::sin(q[kThetaQ]) -
                                                         dq[kYq] * std::cos(q[kThetaQ])));
    }
  }
  EXPECT_LT(worst_product, 1e-15);
  EXPECT_LT(worst_fd, 1e-8);
  EXPECT_LT(worst_sideways, 1e-15);
}
