// The S-curve time law: against its closed forms, finite differences of its own position,
// and properties over seeded random moves — speed and acceleration never above their limits,
// the length covered exactly, speed continuous at the ends, acceleration zero there.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mmprint/planner/time_law.hpp"

using namespace mmprint::planner;

TEST(TimeLaw, RestToRestCruises) {
  // 100 mm at ≤ 20 mm/s, mean acceleration 0.05 m/s²: each speed change lasts 0.4 s and
  // covers 4 mm; 92 mm of cruise take 4.6 s.
  const TimeLaw law(0.1, 0, 0, 0.02, 0.05);
  EXPECT_NEAR(law.v_peak(), 0.02, 1e-15);
  EXPECT_NEAR(law.duration(), 0.4 + 4.6 + 0.4, 1e-12);
  EXPECT_NEAR(law.at(0.2).v, 0.01, 1e-12);  // half-way through the S-curve, half the speed
  EXPECT_NEAR(law.at(0.2).a, 0.1, 1e-12);   // and the peak acceleration, twice the mean
  EXPECT_NEAR(law.at(0.4).s, 0.004, 1e-12);
  EXPECT_NEAR(law.at(law.duration()).s, 0.1, 1e-15);
  EXPECT_EQ(law.at(law.duration()).v, 0.0);
}

TEST(TimeLaw, ShortMoveNeverCruises) {
  // 2 mm from rest to rest at 0.05 m/s² mean: v_p² = a·L → v_p = 10 mm/s, below the cap.
  const TimeLaw law(0.002, 0, 0, 0.05, 0.05);
  EXPECT_NEAR(law.v_peak(), 0.01, 1e-12);
  EXPECT_NEAR(law.duration(), 0.4, 1e-12);
  EXPECT_NEAR(law.at(0.2).s, 0.001, 1e-12);  // symmetric
}

TEST(TimeLaw, DerivativesMatchFiniteDifferences) {
  const TimeLaw law(0.03, 0.004, 0.011, 0.016, 0.03);
  const double h = 1e-6;
  for (double t = h; t < law.duration() - h; t += law.duration() / 97) {
    const PathState a = law.at(t - h), b = law.at(t), c = law.at(t + h);
    EXPECT_NEAR((c.s - a.s) / (2 * h), b.v, 1e-7) << t;
    EXPECT_NEAR((c.v - a.v) / (2 * h), b.a, 1e-4) << t;
  }
}

TEST(TimeLaw, PropertiesOverRandomMoves) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> len(1e-5, 0.2), speed(1e-4, 0.05), acc(0.005, 2.0);
  for (int n = 0; n < 20000; ++n) {
    const double L = len(rng), vmax = speed(rng), a = acc(rng);
    // Ends the lookahead could give: within the cap and reachable from each other.
    double v0 = std::uniform_real_distribution<double>(0, vmax)(rng);
    double v1 = std::uniform_real_distribution<double>(0, vmax)(rng);
    v1 = std::min(v1, std::sqrt(v0 * v0 + 2 * a * L));
    v0 = std::min(v0, std::sqrt(v1 * v1 + 2 * a * L));
    const TimeLaw law(L, v0, v1, vmax, a);
    ASSERT_GT(law.duration(), 0);
    EXPECT_NEAR(law.at(law.duration()).s, L, 1e-12);
    EXPECT_NEAR(law.at(0).v, v0, 1e-12);
    EXPECT_NEAR(law.at(law.duration()).v, v1, 1e-12);
    double s_prev = -1;
    for (int i = 0; i <= 64; ++i) {
      const PathState p = law.at(law.duration() * i / 64);
      ASSERT_GE(p.s, s_prev - 1e-15);  // never backwards
      s_prev = p.s;
      ASSERT_LE(p.v, vmax * (1 + 1e-12));
      ASSERT_GE(p.v, -1e-15);
      ASSERT_LE(std::abs(p.a), 2 * a * (1 + 1e-9));
      ASSERT_LE(p.s, L + 1e-15);
    }
    // Acceleration rising from zero at the start and falling to zero at the end (linearly:
    // 2 % of the phase's peak 2·Δv/T at 1 % of it), so that moves join without a step in a.
    if (law.t_accel() > 1e-6 * law.duration()) {  // (shorter ones drown in rounding)
      const double peak = 2 * (law.v_peak() - law.v_entry()) / law.t_accel();
      EXPECT_NEAR(law.at(law.t_accel() / 100).a, 0.02 * peak, 1e-9 * peak);
    }
    if (law.t_decel() > 1e-6 * law.duration()) {
      const double peak = 2 * (law.v_peak() - law.v_exit()) / law.t_decel();
      EXPECT_NEAR(law.at(law.duration() - law.t_decel() / 100).a, -0.02 * peak, 1e-6 * peak);
    }
  }
}
