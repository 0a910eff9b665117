#include <gtest/gtest.h>

#include <cmath>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/error_stats.hpp"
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

// The summary's figures: exact quantiles, nothing clamped (a part at X5000 was reported with a
// p95 of 20.000 mm, the old histogram's last bin, when it was 180 mm).
TEST(ErrorStats, QuantilesAreTheSamplesOwnAndNeverClamped) {
  using mmprint::runtime::ErrorStats;
  ErrorStats s;
  EXPECT_EQ(s.p95(), 0.0);
  EXPECT_EQ(s.rms(), 0.0);
  // 1000 samples: 0.001 … 1.000 m (far past any bin limit of a millimetre histogram).
  for (int i = 1000; i >= 1; --i) s.add(i * 1e-3);
  EXPECT_TRUE(s.exact());
  EXPECT_EQ(s.count(), 1000u);
  EXPECT_FLOAT_EQ(static_cast<float>(s.p95()), 0.950f);  // nearest rank: the 950th of 1000
  EXPECT_FLOAT_EQ(static_cast<float>(s.quantile(0.5)), 0.500f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.quantile(1.0)), 1.000f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.quantile(0.0001)), 0.001f);
  EXPECT_DOUBLE_EQ(s.max(), 1.0);
  EXPECT_NEAR(s.rms(), std::sqrt(1000.0 * 1001 * 2001 / 6 / 1000) * 1e-3, 1e-12);
  // 180 mm, as at X5000.
  ErrorStats far;
  for (int i = 0; i < 100; ++i) far.add(0.180 + i * 1e-6);
  EXPECT_NEAR(far.p95(), 0.180094, 1e-7);
  EXPECT_LE(far.p95(), far.max());
}

TEST(ErrorStats, PastTheSamplesItKeepsTheBinsGiveTheQuantileWithin0point01Percent) {
  using mmprint::runtime::ErrorStats;
  ErrorStats s(100);  // keeps 100 samples; the rest from the bins
  for (int i = 1; i <= 10000; ++i) s.add(i * 1e-5);  // 0.01 mm … 100 mm
  EXPECT_FALSE(s.exact());
  EXPECT_NEAR(s.p95(), 0.095, 0.095 * 1e-4);
  EXPECT_NEAR(s.quantile(0.01), 0.001, 0.001 * 1e-4);
  EXPECT_LE(s.quantile(1.0), s.max());
  EXPECT_DOUBLE_EQ(s.max(), 0.1);
  // A NaN counts as the worst; zeros as the best.
  ErrorStats odd;
  odd.add(0.0);
  odd.add(std::nan(""));
  EXPECT_EQ(odd.quantile(0.5), 0.0);
  EXPECT_TRUE(std::isinf(odd.max()));
}
