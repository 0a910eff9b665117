// The planner end to end: the joint caps against the arm's polar kinematics, the timeline
// (lead-in, barriers, dwells, extrusion along the path) and the sampled trajectory over seeded
// random paths — on the path, speeds and accelerations within the caps, corners within what
// the joints can turn in one period — and the whole-robot feed-forward on it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mmprint/control/feedforward.hpp"
#include "mmprint/runtime/joint_plan.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "testing.hpp"

using namespace mmprint;
using namespace mmprint::planner;
using mmprint::testing::straight_move;

namespace {

std::vector<Sample> sample_all(Planner& p, Sampler& s) {
  std::vector<Sample> out;
  Segment seg;
  while (p.pop(seg)) s.push(seg);
  Sample x;
  while (s.next(x)) out.push_back(x);
  return out;
}

std::vector<Sample> plan(const std::vector<Move>& moves, const Config& c = default_config(),
                         const std::vector<Action>& after_first = {}) {
  Planner p(c);
  Sampler s(c.control.rate_hz);
  std::vector<Sample> out;
  bool first = true;
  for (const Move& m : moves) {
    p.add(m);
    if (first)
      for (const Action& a : after_first) p.add(a);
    first = false;
    for (const Sample& x : sample_all(p, s)) out.push_back(x);
  }
  p.finish();
  s.finish();
  for (const Sample& x : sample_all(p, s)) out.push_back(x);
  return out;
}

Move extrude(Eigen::Vector3d a, Eigen::Vector3d b, double de, double e_end, double feed = 0.05) {
  Move m = straight_move(a, b, feed);
  m.de = de;
  m.e = e_end;
  m.kind = MoveKind::extrude;
  return m;
}

}  // namespace

TEST(JointCaps, FromTheArmsPolarKinematics) {
  // At reach r the nozzle moves r·rot' across the arm and r' along it: the worst direction
  // needs r' = v or rot' = v/r_min. So v_xy = m·min(r'_max, rot'_max·r_min), and the same for
  // accelerations and for one period's change.
  const Config c = default_config();
  const JointCaps k = JointCaps::from_config(c, 0.8);
  const JointLimits& L = c.limits;
  const double T = 1 / c.control.rate_hz;
  EXPECT_NEAR(k.v_xy, 0.8 * std::min(L.velocity.r_dot, L.velocity.rot_dot * L.r_q[0]), 1e-12);
  EXPECT_NEAR(k.a_xy, 0.8 * std::min(L.acceleration.r_dot, L.acceleration.rot_dot * L.r_q[0]),
              1e-12);
  EXPECT_NEAR(k.jump_xy, k.a_xy * T, 1e-12);
  EXPECT_NEAR(k.v_z, 0.8 * L.velocity.z_dot, 1e-12);
  EXPECT_NEAR(k.a_z, 0.8 * L.acceleration.z_dot, 1e-12);
  EXPECT_EQ(k.v_xy_source, CapSource::r_dot);
  EXPECT_EQ(k.a_xy_source, CapSource::rot_dot);
}

TEST(Planner, LeadInThenTheMoveAndSlowedStats) {
  Config c = default_config();
  Planner p(c);
  p.set_start({0, -0.1, 0.005});
  Move m = straight_move({0, 0, 0.005}, {0.05, 0, 0.005}, 0.1);  // 100 mm/s asked
  m.line = 7;
  p.add(m);
  p.finish();
  Segment s;
  ASSERT_TRUE(p.pop(s));
  EXPECT_EQ(s.line, 0u);  // the lead-in
  EXPECT_NEAR((s.plan.move.end - Eigen::Vector3d(0, 0, 0.005)).norm(), 0, 1e-15);
  ASSERT_TRUE(p.pop(s));
  EXPECT_EQ(s.line, 7u);
  const JointCaps k = JointCaps::from_config(c);
  EXPECT_NEAR(s.law.v_peak(), k.v_xy, 1e-12);  // slowed to what the joints allow
  EXPECT_FALSE(p.pop(s));
  EXPECT_EQ(p.stats().slowed, 2u);
  ASSERT_FALSE(p.stats().worst.empty());
  bool found = false;
  for (const auto& w : p.stats().worst)
    if (w.line == 7) {
      found = true;
      EXPECT_NEAR(w.v_cartesian, 0.1, 1e-12);
      EXPECT_NEAR(w.v_max, k.v_xy, 1e-12);
      EXPECT_EQ(w.by, CapSource::r_dot);
    }
  EXPECT_TRUE(found);
}

TEST(Planner, DwellStopsAndStands) {
  const Config c = default_config();
  Action dwell;
  dwell.kind = ActionKind::dwell;
  dwell.value = 0.5;
  dwell.line = 3;
  const auto out = plan({straight_move({0, 0, 0}, {0.01, 0, 0}, 0.01),
                         straight_move({0.01, 0, 0}, {0.02, 0, 0}, 0.01)},
                        c, {dwell});
  int standing = 0;
  for (const Sample& s : out)
    if (s.line == 3) {
      ++standing;
      EXPECT_NEAR((s.position - Eigen::Vector3d(0.01, 0, 0)).norm(), 0, 1e-12);
      EXPECT_EQ(s.velocity.norm(), 0.0);
    }
  EXPECT_NEAR(standing, 50, 1);  // 0.5 s at 100 Hz
  // Without the dwell the two collinear moves would not stop: here the speed reaches zero.
  double slowest_between = 1;
  for (const Sample& s : out)
    if (s.position.x() > 0.009 && s.position.x() < 0.011)
      slowest_between = std::min(slowest_between, s.velocity.norm());
  EXPECT_LT(slowest_between, 1e-3);
}

TEST(Planner, ExtrusionFollowsThePath) {
  const auto out = plan({extrude({0, 0, 0}, {0.02, 0, 0}, 1e-3, 1e-3),
                         extrude({0.02, 0, 0}, {0.02, 0.01, 0}, 0.5e-3, 1.5e-3)});
  ASSERT_GT(out.size(), 10u);
  for (const Sample& s : out) {
    // e is proportional to the distance along the path: 1 mm of filament per 20 mm, then
    // 0.5 mm per 10 mm.
    const double along = s.position.y() > 1e-12 ? 0.02 + s.position.y() : s.position.x();
    EXPECT_NEAR(s.e, along / 0.02 * 1e-3, 1e-12) << s.t;
  }
  EXPECT_NEAR(out.back().e, 1.5e-3, 1e-15);
  EXPECT_NEAR((out.back().position - Eigen::Vector3d(0.02, 0.01, 0)).norm(), 0, 1e-15);
}

TEST(Planner, RandomPathsStayOnThePathWithinTheCaps) {
  const Config c = default_config();
  const JointCaps k = JointCaps::from_config(c);
  const double T = 1 / c.control.rate_hz;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> step(-0.01, 0.01), feed(0.002, 0.15);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Move> moves;
    Eigen::Vector3d p(0, 0, 0.01);
    for (int i = 0; i < 300; ++i) {
      Eigen::Vector3d q = p + Eigen::Vector3d(step(rng), step(rng), 0.05 * step(rng));
      q.z() = std::max(q.z(), 0.0);
      Move m = straight_move(p, q, feed(rng));
      m.line = static_cast<std::uint64_t>(i + 1);
      moves.push_back(m);
      p = q;
    }
    const auto out = plan(moves, c);
    ASSERT_GT(out.size(), 2u);
    EXPECT_NEAR((out.back().position - p).norm(), 0, 1e-15);
    EXPECT_EQ(out.back().velocity.norm(), 0.0);
    std::size_t seg = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Sample& s = out[i];
      EXPECT_NEAR(s.t, static_cast<double>(i) * T, 1e-9);
      // On the move of its line.
      ASSERT_GE(s.line, 1u);
      const Move& m = moves[s.line - 1];
      const Eigen::Vector3d d = m.end - m.start;
      const double f = std::clamp((s.position - m.start).dot(d) / d.squaredNorm(), 0.0, 1.0);
      ASSERT_LT((m.start + f * d - s.position).norm(), 1e-12);
      ASSERT_GE(s.line, seg);
      seg = s.line;
      // Speeds within the joints' caps, per axis group.
      const double vxy = std::hypot(s.velocity.x(), s.velocity.y());
      ASSERT_LE(vxy, k.v_xy * (1 + 1e-9));
      ASSERT_LE(std::abs(s.velocity.z()), k.v_z * (1 + 1e-9));
      if (i > 0) {
        // Velocity change over one period: the S-curve's acceleration plus at most one
        // corner's turn, both within the caps.
        const Eigen::Vector3d dv = s.velocity - out[i - 1].velocity;
        ASSERT_LE(std::hypot(dv.x(), dv.y()), k.a_xy * T + k.jump_xy + 1e-12) << i;
        ASSERT_LE(std::abs(dv.z()), k.a_z * T + k.jump_z + 1e-12) << i;
      }
    }
  }
}

TEST(Feedforward, TracksASquareAndKeepsTheConstraints) {
  const Config c = default_config();
  control::Feedforward robot(c);
  const Eigen::Vector3d o = robot.nozzle();
  std::vector<Move> moves;
  const Eigen::Vector3d pts[] = {o, o + Eigen::Vector3d(0.1, 0, 0), o + Eigen::Vector3d(0.1, 0.1, 0),
                                 o + Eigen::Vector3d(0, 0.1, 0), o};
  for (int i = 0; i < 4; ++i) {
    Move m = straight_move(pts[i], pts[i + 1], 0.05);
    m.line = static_cast<std::uint64_t>(i + 1);
    moves.push_back(m);
  }
  const auto out = plan(moves, c);
  const double T = robot.period();
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3d next = out[std::min(i + 1, out.size() - 1)].position;
    const kinematics::Q q0 = robot.q();
    const control::FeedforwardStep& st = robot.step(out[i].position, next);
    EXPECT_NE(st.ik.status, kinematics::IkStatus::failed);
    worst = std::max(worst, (st.nozzle - out[i].position).norm());
    const kinematics::Q q1 = robot.q();
    // eq. 6: never sideways; and q moved by η over the period.
    const double th = 0.5 * (q0[2] + q1[2]);
    EXPECT_LT(std::abs(-(q1[0] - q0[0]) * std::sin(th) + (q1[1] - q0[1]) * std::cos(th)), 1e-12);
    EXPECT_NEAR((q1[3] - q0[3]) / T, st.command.eta[2], 1e-9);
    // The arm's loads for that motion: the square is flat, so the vertical screw carries the
    // arm's weight alone (to the few µm/s of z' the IK's corrections leave).
    EXPECT_NEAR(st.command.loads[1], (c.dynamics.z_mass + c.dynamics.r_mass) * 9.81, 0.05);
  }
  EXPECT_LT(worst, 0.01e-3);  // 10 µm
}

TEST(JointTrajectory, TheThesisExperiment) {
  // examples/thesis-trajectory.yaml: section 3.2, every piece s(τ) = 3τ² − 2τ³.
  const Config c = default_config();
  JointTrajectory t = mmprint::runtime::load_joint_plan(
      std::string(MMPRINT_SOURCE_DIR) + "/examples/thesis-trajectory.yaml", c);
  EXPECT_NEAR(t.duration(), 65.0, 1e-12);
  EXPECT_TRUE(t.check(c.limits).empty());
  const auto q = [&](double s) { return t.at(s); };
  // Half-way through the platform's 10 cm (t = 5 … 15 s): 5 cm, heading unchanged.
  EXPECT_NEAR(q(10)[0], 0.05, 1e-12);
  EXPECT_NEAR(q(15)[0], 0.10, 1e-12);
  // The revolute joint at a quarter of its way out (τ = ¼: s = 5/32) and back at 35 s.
  EXPECT_NEAR(q(15 + 2.5)[3], 0.25 * 5.0 / 32, 1e-12);
  EXPECT_NEAR(q(25)[3], 0.25, 1e-12);
  EXPECT_NEAR(q(35)[3], 0.0, 1e-12);
  // The turn: 10° about the wheel-axis centre, which stays put.
  EXPECT_NEAR(q(45)[2], 0.1745, 1e-12);
  EXPECT_NEAR(q(45)[0], 0.10, 1e-12);
  // Both prismatic joints 2 cm out at 55 s, back at 60 s; still until 65 s.
  EXPECT_NEAR(q(55)[4] - q(45)[4], 0.02, 1e-12);
  EXPECT_NEAR(q(55)[5] - q(45)[5], 0.02, 1e-12);
  EXPECT_NEAR((q(65) - q(60)).norm(), 0, 1e-15);
  EXPECT_NEAR(q(60)[5], q(0)[5], 1e-12);
  // Sampled: η is the secant of q (q_{k+1} = q_k + η_k·T for the arm), and the speeds peak at
  // 1.5·Δ/T in the middle of each piece: 15 mm/s for the platform's 10 cm in 10 s.
  JointSample s, prev;
  double vmax = 0;
  int rows = 0;
  bool first = true;
  while (t.next(s)) {
    if (!first) {
      for (int k = 3; k < 6; ++k) EXPECT_NEAR(prev.q[k] + prev.eta[k - 1] * 0.01, s.q[k], 1e-12);
    }
    vmax = std::max(vmax, std::abs(s.eta[0]));
    prev = s;
    first = false;
    ++rows;
  }
  EXPECT_EQ(rows, 6501);
  EXPECT_NEAR(vmax, 0.015, 1e-5);
}
