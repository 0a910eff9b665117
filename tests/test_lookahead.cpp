// The lookahead planner: known junction speeds, and properties over seeded random paths —
// every speed within its caps, every change reachable at the move's acceleration, speeds
// continuous from move to move, at rest at both ends, memory bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/planner/lookahead.hpp"
#include "testing.hpp"

using namespace mmprint;
using namespace mmprint::planner;

namespace {

MotionLimits limits() {
  MotionLimits l = planner::default_motion_limits();
  l.max_velocity_xy = 0.2;
  l.max_accel_xy = 2.0;
  l.junction_deviation = 0.05e-3;
  return l;
}

using mmprint::testing::straight_move;

std::vector<PlannedMove> plan_all(const std::vector<Move>& moves, std::size_t capacity = 512,
                                  std::size_t* max_queued = nullptr) {
  Lookahead la(capacity);
  la.set_limits(limits());
  std::vector<PlannedMove> out;
  PlannedMove p;
  for (const Move& m : moves) {
    la.push(m);
    if (max_queued) *max_queued = std::max(*max_queued, la.queued());
    while (la.pop(p)) out.push_back(p);
  }
  la.flush();
  while (la.pop(p)) out.push_back(p);
  return out;
}

}  // namespace

TEST(Lookahead, StraightOnKeepsTheSpeed) {
  const auto out =
      plan_all({straight_move({0, 0, 0}, {0.05, 0, 0}), straight_move({0.05, 0, 0}, {0.1, 0, 0})});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].v_entry, 0.0);
  EXPECT_NEAR(out[0].v_exit, 0.1, 1e-12);  // 50 mm at 1 m/s² reaches 0.1 m/s (needs 5 mm)
  EXPECT_NEAR(out[1].v_entry, 0.1, 1e-12);
  EXPECT_EQ(out[1].v_exit, 0.0);
}

TEST(Lookahead, RightAngleCornerFollowsJunctionDeviation) {
  const auto out = plan_all(
      {straight_move({0, 0, 0}, {0.05, 0, 0}), straight_move({0.05, 0, 0}, {0.05, 0.05, 0})});
  // θ = 90°: sin(θ/2) = √½, v² = a·δ·s/(1 − s).
  const double s = std::sqrt(0.5);
  const double expected = std::sqrt(1.0 * 0.05e-3 * s / (1 - s));
  EXPECT_NEAR(out[0].v_exit, expected, 1e-12);
  EXPECT_NEAR(out[1].v_entry, expected, 1e-12);
}

TEST(Lookahead, ReversalStops) {
  const auto out =
      plan_all({straight_move({0, 0, 0}, {0.05, 0, 0}), straight_move({0.05, 0, 0}, {0.0, 0, 0})});
  EXPECT_EQ(out[0].v_exit, 0.0);
  EXPECT_EQ(out[1].v_entry, 0.0);
}

TEST(Lookahead, ShortZigZagIsCappedByTheCentripetalLimit) {
  // 0.45 mm steps at a 45° zig-zag: the arc of the junction must fit in half of each move.
  std::vector<Move> moves;
  Eigen::Vector3d p(0, 0, 0);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d q = p + Eigen::Vector3d(0.45e-3, k % 2 ? 0.45e-3 : -0.45e-3, 0);
    moves.push_back(straight_move(p, q));
    p = q;
  }
  Lookahead la;
  MotionLimits l = limits();
  l.junction_deviation = 1e-3;  // generous, so that the centripetal cap is the one that binds
  la.set_limits(l);
  std::vector<PlannedMove> out;
  PlannedMove pm;
  for (const Move& m : moves) {
    la.push(m);
    while (la.pop(pm)) out.push_back(pm);
  }
  la.flush();
  while (la.pop(pm)) out.push_back(pm);
  const double L = std::sqrt(2) * 0.45e-3, tan_half = 1.0;  // θ = 90°
  const double cap = std::sqrt(0.5 * L * tan_half * 1.0);
  double worst = 0;
  for (const auto& m : out) worst = std::max(worst, m.v_entry);
  EXPECT_LE(worst, cap * (1 + 1e-12));
  EXPECT_GT(worst, 0.9 * cap);
}

TEST(Lookahead, PropertiesOverSeededRandomPaths) {
  for (const std::size_t capacity : {4u, 32u, 512u}) {
    std::mt19937 rng(static_cast<unsigned>(capacity));
    std::uniform_real_distribution<double> u(-1, 1), len(1e-5, 0.05), feed(0.005, 0.3);
    std::vector<Move> moves;
    Eigen::Vector3d p(0, 0, 0);
    for (int k = 0; k < 20000; ++k) {
      Eigen::Vector3d d(u(rng), u(rng), 0.05 * u(rng));
      if (k % 7 == 0)
        d = moves.empty() ? d : Eigen::Vector3d(moves.back().end - moves.back().start);
      const Eigen::Vector3d q = p + len(rng) * d.normalized();
      Move m = straight_move(p, q, feed(rng), 0.5 + u(rng) * 0.4);
      if (k % 5 == 0) m.de = 1e-4 * len(rng);
      moves.push_back(m);
      p = q;
    }
    std::size_t max_queued = 0;
    const auto out = plan_all(moves, capacity, &max_queued);
    ASSERT_EQ(out.size(), moves.size());
    EXPECT_LE(max_queued, capacity);
    EXPECT_EQ(out.front().v_entry, 0.0);
    EXPECT_EQ(out.back().v_exit, 0.0);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const PlannedMove& m = out[i];
      ASSERT_TRUE(std::isfinite(m.v_entry) && std::isfinite(m.v_exit));
      ASSERT_GE(m.v_entry, 0);
      ASSERT_LE(m.v_entry, m.v_max * (1 + 1e-12)) << i;
      ASSERT_LE(m.v_exit, m.v_max * (1 + 1e-12)) << i;
      ASSERT_LE(m.v_entry * m.v_entry, m.junction_v2 * (1 + 1e-12) + 1e-300) << i;
      // Reachable within the move at its acceleration, both ways.
      ASSERT_LE(std::abs(m.v_exit * m.v_exit - m.v_entry * m.v_entry),
                2 * m.accel * m.length * (1 + 1e-9) + 1e-18)
          << i;
      if (i + 1 < out.size()) {
        ASSERT_NEAR(m.v_exit, out[i + 1].v_entry, 1e-12) << i;
      }
    }
  }
}
