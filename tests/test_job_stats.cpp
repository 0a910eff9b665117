#include <gtest/gtest.h>

#include <cmath>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/job_stats.hpp"
#include "testing.hpp"

using namespace mmprint;
using mmprint::runtime::TimeEstimate;

namespace {
using mmprint::testing::straight_move;
MotionLimits roomy() {
  MotionLimits l = planner::default_motion_limits();
  l.max_velocity_xy = 10;
  l.max_accel_xy = 100;
  return l;
}
}  // namespace

TEST(TimeEstimate, OneMoveIsATrapezoid) {
  // 100 mm at 50 mm/s with 1 m/s²: 50 ms ramps of 1.25 mm each, 97.5 mm cruising.
  TimeEstimate t;
  t.add(straight_move({0, 0, 0}, {0.1, 0, 0}, 0.05, 1.0), roomy());
  t.finish();
  EXPECT_NEAR(t.estimate(), 0.05 + 0.0975 / 0.05 + 0.05, 1e-12);
  EXPECT_NEAR(t.upper(), t.estimate(), 1e-12);
  EXPECT_NEAR(t.lower(), 0.1 / 0.05, 1e-12);
  // Too short to reach the feed: a triangle, 2·√(d/a).
  TimeEstimate s;
  s.add(straight_move({0, 0, 0}, {0.001, 0, 0}, 0.05, 1.0), roomy());
  s.finish();
  EXPECT_NEAR(s.estimate(), 2 * std::sqrt(0.001 / 1.0), 1e-12);
}

TEST(TimeEstimate, CollinearMovesDoNotStop) {
  TimeEstimate one, two;
  one.add(straight_move({0, 0, 0}, {0.1, 0, 0}, 0.05, 1.0), roomy());
  one.finish();
  two.add(straight_move({0, 0, 0}, {0.05, 0, 0}, 0.05, 1.0), roomy());
  two.add(straight_move({0.05, 0, 0}, {0.1, 0, 0}, 0.05, 1.0), roomy());
  two.finish();
  EXPECT_NEAR(two.estimate(), one.estimate(), 1e-9);
  EXPECT_GT(two.upper(), two.estimate() + 0.04);  // the bound stops between them
}

TEST(TimeEstimate, ReversalStops) {
  TimeEstimate t;
  t.add(straight_move({0, 0, 0}, {0.1, 0, 0}, 0.05, 1.0), roomy());
  t.add(straight_move({0.1, 0, 0}, {0, 0, 0}, 0.05, 1.0), roomy());
  t.finish();
  EXPECT_NEAR(t.estimate(), t.upper(), 1e-12);
}

TEST(TimeEstimate, SpeedCappedByTheLimits) {
  MotionLimits l = roomy();
  l.max_velocity_z = 0.005;
  TimeEstimate t;
  t.add(straight_move({0, 0, 0}, {0, 0, 0.01}, 0.05, 100.0), l);
  t.finish();
  EXPECT_NEAR(t.lower(), 0.01 / 0.005, 1e-12);
}
