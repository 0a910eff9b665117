// The simulated robot's kinematics against closed forms: a straight run and a turn on the
// spot (ideal), the arc that unequal wheel radii make (the drift the vision issue corrects),
// backlash on reversal, the vertical screw holding the arm, and determinism by seed.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mmprint/core/config.hpp"
#include "mmprint/kinematics/robot_model.hpp"
#include "mmprint/sim/robot.hpp"
#include "mmprint/sim/true_geometry.hpp"

using namespace mmprint;
using namespace mmprint::sim;

namespace {

Config ideal() {
  Config c = default_config();
  c.sim.ideal = 1;
  return c;
}

// Sets the wheels' bytes (mode 0) and keeps the boards alive while running.
void drive(Robot& r, std::uint8_t left, std::uint8_t right, double seconds) {
  r.board(0).write(0, left);
  r.board(0).write(1, right);
  for (double t = 0; t < seconds - 1e-9; t += 0.01) {
    r.advance(0.01);
    for (int b = 0; b < Robot::kBoards; ++b) r.board(b).read(10);  // the bridge polls
  }
}

}  // namespace

TEST(SimRobot, IdealStraightRunFollowsTheWheels) {
  const Config c = ideal();
  Robot r(c);
  drive(r, 160, 160, 2.0);
  const double phi = r.board(0).motor(0).angle();
  EXPECT_GT(phi, 2.0);
  EXPECT_EQ(r.q()[2], 0.0);  // identical wheels: not the least turn
  EXPECT_NEAR(r.q()[0], phi * c.platform.wheel_radius, 1e-12);
  EXPECT_EQ(r.q()[1], 0.0);
}

// The heading is the wheels' difference, θ = r·(φ_R − φ_L)/b, whatever the motion; on the spot
// the platform barely moves (the two motors differ only by their encoders' rounding, through
// the regulation).
TEST(SimRobot, IdealTurnOnTheSpot) {
  const Config c = ideal();
  Robot r(c);
  drive(r, 96, 160, 2.0);  // −32 and +32 steps
  const double left = r.board(0).motor(0).angle(), right = r.board(0).motor(1).angle();
  const double rw = c.platform.wheel_radius, b = c.platform.track_width;
  EXPECT_GT(right, 5.0);
  EXPECT_NEAR(r.q()[2], rw * (right - left) / b, 1e-12);
  EXPECT_LT(std::hypot(r.q()[0], r.q()[1]), 0.01 * rw * (right - left) / 2);
}

// Both wheels turn through the same angle φ, but their radii differ: the platform turns by
// φ·(r_R − r_L)/b_true while it rolls φ·(r_L + r_R)/2.
TEST(SimRobot, UnequalWheelsDriftOnAnArc) {
  Config c = default_config();
  c.sim.platform.slip = 0;
  c.sim.platform.floor_noise = 0;
  Robot r(c);
  drive(r, 170, 170, 3.0);
  const double phi = r.board(0).motor(0).angle();
  ASSERT_DOUBLE_EQ(phi, r.board(0).motor(1).angle());
  const double rl = c.platform.wheel_radius * (1 + c.sim.platform.wheel_radius_error[0]);
  const double rr = c.platform.wheel_radius * (1 + c.sim.platform.wheel_radius_error[1]);
  const double b = c.platform.track_width * (1 + c.sim.platform.track_width_error);
  const double theta = phi * (rr - rl) / b, s = phi * (rl + rr) / 2;
  EXPECT_NEAR(r.q()[2], theta, 1e-12);
  EXPECT_LT(r.q()[2], 0);  // the right wheel is the smaller: a turn to the right
  // On the arc of that radius: chord s·sinc(θ/2) along the mean heading.
  const double chord = s * std::sin(theta / 2) / (theta / 2);
  EXPECT_NEAR(r.q()[0], chord * std::cos(theta / 2), 1e-9);
  EXPECT_NEAR(r.q()[1], chord * std::sin(theta / 2), 1e-9);
}

// After a reversal the motor turns back through the whole gap before the joint moves.
TEST(SimRobot, RevoluteBacklashOnReversal) {
  const Config c = default_config();
  Robot r(c);
  const double gap = c.sim.joints.backlash[0], k = 1 / c.drive.worm_ratio;
  Md25& b = r.board(1);
  b.write(14, 10);
  b.write(0, 200);
  r.advance(1.0);
  b.write(0, 56);  // reverse
  double turning_point = b.motor(0).angle(), joint = r.q()[3];
  bool moved = false;
  for (int i = 0; i < 2000 && !moved; ++i) {
    r.advance(1e-3);
    turning_point = std::max(turning_point, b.motor(0).angle());
    moved = r.q()[3] < joint;
    joint = r.q()[3];
  }
  ASSERT_TRUE(moved);
  // Taken up within one step's motion of the motor (at most ~2.3 rad/s × 1 ms here).
  EXPECT_NEAR(turning_point - b.motor(0).angle(), gap / k, 3e-3);
}

TEST(SimRobot, VerticalScrewHoldsTheArmAtRest) {
  const Config c = default_config();
  Robot r(c);
  const double z = r.q()[4];
  r.advance(2.0);
  EXPECT_EQ(r.q()[4], z);
  EXPECT_EQ(r.board(2).motor(0).speed(), 0.0);
}

TEST(SimRobot, DeterministicForASeed) {
  Config c = default_config();
  c.sim.platform.slip = 0.02;
  Robot a(c), b(c);
  drive(a, 180, 175, 2.0);
  drive(b, 180, 175, 2.0);
  EXPECT_EQ(a.q(), b.q());
  c.sim.seed = 2;
  Robot d(c);
  drive(d, 180, 175, 2.0);
  EXPECT_NE(a.q()[0], d.q()[0]);
  EXPECT_NE(a.wheel_slip(0), 0.0);
}

// The plant's kinematics are its own (frame by frame as the robot is built), not the host's
// DH chain: on the drawing's geometry the two must agree for any q; each offset of
// sim.geometry moves the true nozzle by what it says, and nothing else.
TEST(SimRobot, TrueKinematicsAgreeWithTheDrawingAndFollowItsOffsets) {
  Config c = default_config();
  const kinematics::RobotModel host(c.geometry);
  const TrueGeometry drawn = TrueGeometry::of(c);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 500; ++n) {
    TrueQ q;
    q << u(rng), u(rng), 3 * u(rng), 1.5 * u(rng), 0.07 + 0.07 * u(rng), 0.17 + 0.12 * u(rng);
    EXPECT_LT((drawn.nozzle(q) - host.nozzle(q)).norm(), 1e-15) << "case " << n;
  }
  TrueQ q;
  q << 0.3, -0.2, 0.7, 0.4, 0.05, 0.2;
  const Eigen::Vector3d base = drawn.nozzle(q);
  const double bearing = q[2] + q[3];  // the arm's direction: (sin, −cos) of it
  c.sim.geometry.reach = 1e-3;         // the arm 1 mm longer than drawn
  EXPECT_LT((TrueGeometry::of(c).nozzle(q) - base -
             1e-3 * Eigen::Vector3d(std::sin(bearing), -std::cos(bearing), 0))
                .norm(),
            1e-15);
  c.sim.geometry.reach = 0;
  c.sim.geometry.ee = 1e-3;  // the nozzle 1 mm longer
  EXPECT_LT((TrueGeometry::of(c).nozzle(q) - base - Eigen::Vector3d(0, 0, -1e-3)).norm(), 1e-15);
  c.sim.geometry.ee = 0;
  c.sim.geometry.dbase = 1e-3;  // the base 1 mm further from the wheel axis (α = 0: sideways)
  EXPECT_LT((TrueGeometry::of(c).nozzle(q) - base -
             1e-3 * Eigen::Vector3d(std::sin(q[2]), -std::cos(q[2]), 0))
                .norm(),
            1e-15);
  // The robot reports the nozzle of its true geometry.
  const Robot r(c);
  EXPECT_LT((r.nozzle() - TrueGeometry::of(c).nozzle(r.q())).norm(), 1e-15);
  EXPECT_GT((r.nozzle() - host.nozzle(r.q())).norm(), 0.99e-3);
}
