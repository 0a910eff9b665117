// The platform's tracking laws (eq. 33–36 and Kanayama's) and the odometry EKF: the errors in
// the platform frame, the laws at zero error, closed-loop convergence on a curved reference
// with Kanayama's Lyapunov function non-increasing, the critical damping of k3² = 4·k2, the
// thesis' k4 term, the EKF's Jacobians against finite differences, its fusion against the
// scalar closed form, and the gate.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mmprint/control/odometry_ekf.hpp"
#include "mmprint/control/platform_law.hpp"

using namespace mmprint;
using namespace mmprint::control;

namespace {

// The exact unicycle step for constant (v, ω) over h.
Eigen::Vector3d unicycle(const Eigen::Vector3d& x, double v, double w, double h) {
  const double half = 0.5 * w * h;
  const double chord = std::abs(half) < 1e-12 ? v * h : v * h * std::sin(half) / half;
  return {x[0] + chord * std::cos(x[2] + half), x[1] + chord * std::sin(x[2] + half), x[2] + w * h};
}

}  // namespace

TEST(PlatformLaw, ErrorsInThePlatformFrame) {
  // Heading 90°: the world's +x is the platform's right (−L), +y its front (+D).
  const PlatformErrors e = PlatformTracking::errors({1, 2, std::numbers::pi / 2}, {1.5, 2.25, std::numbers::pi / 2 + 0.1});
  EXPECT_NEAR(e.d, 0.25, 1e-15);
  EXPECT_NEAR(e.l, -0.5, 1e-15);
  EXPECT_NEAR(e.theta, 0.1, 1e-15);
  EXPECT_NEAR(PlatformTracking::errors({0, 0, 3.0}, {0, 0, -3.0}).theta, 2 * std::numbers::pi - 6.0, 1e-15);
}

TEST(PlatformLaw, ZeroErrorGivesTheReferenceSpeeds) {
  const Config c = default_config();
  for (const auto law : {PlatformTracking::Law::thesis, PlatformTracking::Law::kanayama}) {
    const PlatformTracking t(law, c.control.platform);
    PlatformReference r;
    r.pose = {0.3, -0.2, 0.7};
    r.v = 0.04;
    r.omega = -0.1;
    const PlatformCommand u = t.command(r.pose, r);
    EXPECT_DOUBLE_EQ(u.v, 0.04);
    EXPECT_DOUBLE_EQ(u.omega, -0.1);
  }
}

// From an offset start onto a reference driving a circle: the errors vanish, and Kanayama's
// V = (e_D² + e_L²)/2 + (1 − cos e_θ)/k2 never grows (beyond the discrete step's O(h²)).
TEST(PlatformLaw, KanayamaConvergesWithADecreasingLyapunovFunction) {
  const Config c = default_config();
  const PlatformLawConfig& k = c.control.platform;
  const PlatformTracking t(PlatformTracking::Law::kanayama, k);
  const double h = 1e-3, v = 0.05, w = 0.1;
  Eigen::Vector3d ref(0, 0, 0), x(-0.03, 0.04, 0.3);
  double last_v = 1e300;
  for (int n = 0; n < 60000; ++n) {  // 60 s
    const PlatformErrors e = PlatformTracking::errors(x, ref);
    const double lyap = 0.5 * (e.d * e.d + e.l * e.l) + (1 - std::cos(e.theta)) / k.k2;
    ASSERT_LE(lyap, last_v + 1e-12) << "step " << n;
    last_v = lyap;
    const PlatformCommand u = t.command(x, {ref, v, w});
    x = unicycle(x, u.v, u.omega, h);
    ref = unicycle(ref, v, w, h);
  }
  const PlatformErrors e = PlatformTracking::errors(x, ref);
  EXPECT_LT(std::hypot(e.d, e.l), 1e-6);
  EXPECT_LT(std::abs(e.theta), 1e-6);
}

// Linearised at constant v_d the lateral error is a critically damped second-order system:
// from a pure lateral offset it decays without crossing zero; with a quarter of k3 it does.
TEST(PlatformLaw, CriticalDampingAtK3SquaredEqualFourK2) {
  Config c = default_config();
  const auto crosses = [&](double k3) {
    PlatformLawConfig k = c.control.platform;
    k.k3 = k3;
    const PlatformTracking t(PlatformTracking::Law::kanayama, k);
    const double h = 1e-3, v = 0.02;
    Eigen::Vector3d ref(0, 0, 0), x(0, -2e-3, 0);  // 2 mm to the right of the reference
    for (int n = 0; n < 30000; ++n) {
      const PlatformCommand u = t.command(x, {ref, v, 0});
      x = unicycle(x, u.v, u.omega, h);
      ref = unicycle(ref, v, 0, h);
      if (PlatformTracking::errors(x, ref).l < -1e-9) return true;
    }
    return false;
  };
  ASSERT_DOUBLE_EQ(c.control.platform.k3 * c.control.platform.k3, 4 * c.control.platform.k2);
  EXPECT_FALSE(crosses(c.control.platform.k3));
  EXPECT_TRUE(crosses(0.25 * c.control.platform.k3));
}

TEST(PlatformLaw, ThesisK4TermFollowsTheSignOfTheDrivingError) {
  const Config c = default_config();
  const PlatformLawConfig& k = c.control.platform;
  const PlatformTracking thesis(PlatformTracking::Law::thesis, k);
  const PlatformTracking kanayama(PlatformTracking::Law::kanayama, k);
  PlatformReference r;
  r.v = 0.02;
  for (const double ed : {-0.01, 0.0, 0.01}) {
    r.pose = {ed, 0.004, 0};  // the platform at the origin facing +x: e_D = ed, e_L = 4 mm
    const double extra = thesis.command({0, 0, 0}, r).v - kanayama.command({0, 0, 0}, r).v;
    EXPECT_NEAR(extra, (ed < 0 ? -1 : 1) * k.k4 * 0.004 * 0.004, 1e-15) << ed;
  }
}

TEST(OdometryEkf, JacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const double b = 0.25, d = 1e-6;
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector3d x(u(rng), u(rng), 3 * u(rng));
    const double l = 0.01 * u(rng), r = 0.01 * u(rng);
    Eigen::Matrix3d f;
    Eigen::Matrix<double, 3, 2> g;
    OdometryEkf::jacobians(x, l, r, b, f, g);
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d hi = x, lo = x;
      hi[j] += d;
      lo[j] -= d;
      const Eigen::Vector3d col = (OdometryEkf::motion(hi, l, r, b) - OdometryEkf::motion(lo, l, r, b)) / (2 * d);
      ASSERT_LT((col - f.col(j)).norm(), 1e-8);
    }
    const Eigen::Vector3d gl = (OdometryEkf::motion(x, l + d, r, b) - OdometryEkf::motion(x, l - d, r, b)) / (2 * d);
    const Eigen::Vector3d gr = (OdometryEkf::motion(x, l, r + d, b) - OdometryEkf::motion(x, l, r - d, b)) / (2 * d);
    ASSERT_LT((gl - g.col(0)).norm(), 1e-8);
    ASSERT_LT((gr - g.col(1)).norm(), 1e-8);
  }
}

TEST(OdometryEkf, PredictionIsTheOdometryAndItsVarianceGrowsWithDistance) {
  const Config c = default_config();
  OdometryEkf f = OdometryEkf::from_config(c);
  Eigen::Vector3d x = c.platform.initial_pose;
  double trace = 0;
  for (int n = 0; n < 1000; ++n) {
    const double l = 1e-3, r = 1.2e-3;
    f.predict(l, r);
    x = OdometryEkf::motion(x, l, r, c.platform.track_width);
    ASSERT_GT(f.covariance().trace(), trace);
    trace = f.covariance().trace();
  }
  EXPECT_LT((f.pose() - x).norm(), 1e-15);
  // Straight ahead, the heading's variance is the wheels' through Δθ = (r − l)/b:
  // k·(|l| + |r|)/b² summed over the steps.
  OdometryEkf s(c.platform.track_width, 1e-5);
  s.reset({0, 0, 0});
  for (int n = 0; n < 100; ++n) s.predict(0.01, 0.01);
  EXPECT_NEAR(s.covariance()(2, 2), 100 * 1e-5 * 0.02 / (0.25 * 0.25), 1e-15);
}

// Independent coordinates: each fused value is the variance-weighted mean, (r·x + p·z)/(p + r),
// with variance p·r/(p + r).
TEST(OdometryEkf, UpdateIsTheWeightedMeanAndTheGateRejectsOutliers) {
  OdometryEkf f(0.25, 1e-5);
  const Eigen::Vector3d p(4e-6, 9e-6, 1e-4), r(1e-6, 1e-6, 4e-4);
  f.reset({1, 2, 0.3}, p.asDiagonal());
  const Eigen::Vector3d z(1.002, 1.997, 0.31);
  ASSERT_TRUE(f.update(z, r.asDiagonal()));
  const Eigen::Vector3d x0(1, 2, 0.3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.pose()[i], (r[i] * x0[i] + p[i] * z[i]) / (p[i] + r[i]), 1e-15);
    EXPECT_NEAR(f.covariance()(i, i), p[i] * r[i] / (p[i] + r[i]), 1e-18);
  }
  // 20 cm off with millimetre covariances: far beyond the gate, nothing changes.
  const Eigen::Vector3d before = f.pose();
  EXPECT_FALSE(f.update({1.2, 2, 0.3}, r.asDiagonal()));
  EXPECT_EQ(f.pose(), before);
  EXPECT_GT(f.last_mahalanobis2(), OdometryEkf::kGate999);
}

// Above control.platform.gain_speed the gains scale so that the lateral error's response
// keeps the time it has at that speed instead of quickening with v: a 2-mm offset closes to
// 0.2 mm in the same time at the derived gain_speed and at four times it; uncapped, in about a
// quarter of it. The derived speed is the revolute joint's acceleration over its speed limit
// over k3: 1.5 / (0.55 · 100) m/s.
TEST(PlatformLaw, AboveGainSpeedTheLateralResponseKeepsItsTime) {
  const Config c = default_config();
  const double gs = PlatformTracking::derived_gain_speed(c);
  EXPECT_DOUBLE_EQ(gs, 1.5 / (0.55 * 100));
  const auto settle = [](const PlatformTracking& t, double v) {
    const double h = 1e-3;
    Eigen::Vector3d ref(0, 0, 0), x(0, -2e-3, 0);
    for (int n = 0; n < 200000; ++n) {
      if (std::abs(PlatformTracking::errors(x, ref).l) < 0.2e-3) return n * h;
      const PlatformCommand u = t.command(x, {ref, v, 0});
      x = unicycle(x, u.v, u.omega, h);
      ref = unicycle(ref, v, 0, h);
    }
    return 1e9;
  };
  const PlatformTracking capped = PlatformTracking::from_config(c);
  const double at = settle(capped, gs), above = settle(capped, 4 * gs);
  EXPECT_NEAR(above / at, 1.0, 0.02) << at << " s, " << above << " s";
  Config uncapped_config = c;
  uncapped_config.control.platform.gain_speed = 10;  // never reached
  const PlatformTracking uncapped = PlatformTracking::from_config(uncapped_config);
  // A quarter of the time, a little less with k5's share, which does not scale (measured 0.213).
  EXPECT_NEAR(settle(uncapped, 4 * gs) / at, 0.213, 0.02);
}
