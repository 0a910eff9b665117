// The robot's forward kinematics against an independent library: orocos KDL, its chain built
// here as the robot is built — three joints of the platform on the floor (x, y, heading), the
// arm's base beside the wheel axis, the revolute joint, the vertical and the horizontal
// leadscrews (not from the host's DH table) — against the host's closed form and DH product
// and the plant's own kinematics (sim/true_geometry). The Jacobian's position rows too, as
// KDL's ChainJntToJacSolver gives them.
#include <gtest/gtest.h>

#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "mmprint/core/config.hpp"
#include "mmprint/kinematics/robot_model.hpp"
#include "mmprint/sim/true_geometry.hpp"

using namespace mmprint;

namespace {

KDL::Chain built_robot(const Geometry& g) {
  using KDL::Frame;
  using KDL::Joint;
  using KDL::Segment;
  using KDL::Vector;
  KDL::Chain c;
  c.addSegment(Segment(Joint(Joint::TransX)));  // x_q
  c.addSegment(Segment(Joint(Joint::TransY)));  // y_q
  c.addSegment(Segment(Joint(Joint::RotZ)));    // θ_q: the platform's frame, at its wheel axis
  // The arm's base: beside the axis, on the platform's right (at α = 0), hplat up.
  c.addSegment(Segment(Joint(Joint::None), Frame(Vector(-g.dbase * std::sin(g.alpha),
                                                        -g.dbase * std::cos(g.alpha), g.hplat))));
  c.addSegment(Segment(Joint(Joint::RotZ)));    // rot_q
  c.addSegment(Segment(Joint(Joint::TransZ)));  // z_q
  // r_q along the carriage's −y, the nozzle ee below the arm.
  c.addSegment(Segment(Joint(Vector::Zero(), Vector(0, -1, 0), Joint::TransAxis),
                       Frame(Vector(0, 0, -g.ee))));
  return c;
}

Eigen::Vector3d kdl_nozzle(const KDL::Chain& chain, const kinematics::Q& q) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray j(6);
  for (int i = 0; i < 6; ++i) j(static_cast<unsigned>(i)) = q[i];
  KDL::Frame f;
  EXPECT_GE(fk.JntToCart(j, f), 0);
  return {f.p.x(), f.p.y(), f.p.z()};
}

kinematics::Q random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  kinematics::Q q;
  q << 2 * u(rng), 2 * u(rng), 3.1 * u(rng), 1.5 * u(rng), 0.075 + 0.075 * u(rng),
      0.175 + 0.125 * u(rng);
  return q;
}

}  // namespace

TEST(KinematicsAgainstKdl, ForwardKinematicsOfHostAndPlant) {
  Config c = default_config();
  c.geometry.alpha = 0.3;  // an offset at an angle, so that α's sign matters
  c.geometry.dbase = 0.12;
  const KDL::Chain chain = built_robot(c.geometry);
  const kinematics::RobotModel host(c.geometry);
  const kinematics::DhChain dh = host.dh_chain();
  const sim::TrueGeometry plant = sim::TrueGeometry::of(c);
  std::mt19937_64 rng(3);
  double worst = 0;
  for (int n = 0; n < 1000; ++n) {
    const kinematics::Q q = random_q(rng);
    const Eigen::Vector3d ref = kdl_nozzle(chain, q);
    worst = std::max({worst, (host.nozzle(q) - ref).norm(), (plant.nozzle(q) - ref).norm()});
    EXPECT_LT((host.nozzle(q) - ref).norm(), 1e-14) << "closed form, case " << n;
    EXPECT_LT((dh.forward(q).translation() - ref).norm(), 1e-14) << "DH product, case " << n;
    EXPECT_LT((plant.nozzle(q) - ref).norm(), 1e-14) << "the plant's, case " << n;
  }
  RecordProperty("worst_m", std::to_string(worst));
}

TEST(KinematicsAgainstKdl, JacobianPositionRows) {
  const Config c = default_config();
  const KDL::Chain chain = built_robot(c.geometry);
  const kinematics::RobotModel host(c.geometry);
  KDL::ChainJntToJacSolver solver(chain);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 200; ++n) {
    const kinematics::Q q = random_q(rng);
    KDL::JntArray j(6);
    for (int i = 0; i < 6; ++i) j(static_cast<unsigned>(i)) = q[i];
    KDL::Jacobian ref(6);
    ASSERT_GE(solver.JntToJac(j, ref), 0);
    const kinematics::Jacobian jac = host.jacobian(q);  // ∂[x, y, z, yaw]/∂q
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 6; ++col)
        EXPECT_NEAR(jac(row, col), ref(static_cast<unsigned>(row), static_cast<unsigned>(col)),
                    1e-13)
            << "row " << row << " col " << col << " case " << n;
  }
}
