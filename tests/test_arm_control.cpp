// The arm joints' laws: the NMPC's gains are the minimiser of eq. 28 (checked by minimising
// the predicted cost numerically), its model matches the recursive Newton–Euler, on the exact
// model it tracks a cubic reference, and its uncertainty estimate (eq. 32) removes the error a
// constant disturbance leaves; the PI baseline's integral does the same without a model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mmprint/control/arm_control.hpp"
#include "mmprint/control/arm_loads.hpp"
#include "mmprint/kinematics/newton_euler.hpp"

using namespace mmprint;
using namespace mmprint::control;

namespace {

// κ(a) = ½∫₀^τ (e + s·ė + s²/2·a)² ds by Simpson's rule on 2000 intervals.
double predicted_cost(double e, double ed, double a, double tau) {
  const int n = 2000;
  const double h = tau / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double s = i * h, err = e + s * ed + 0.5 * s * s * a;
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * err * err;
  }
  return 0.5 * sum * h / 3;
}

// A cubic from q0 at rest to q1 at rest in time d, at t.
ArmReference cubic(const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, double d, double t) {
  ArmReference r;
  const double u = std::clamp(t / d, 0.0, 1.0);
  const Eigen::Vector3d dq = q1 - q0;
  r.q = q0 + dq * (3 * u * u - 2 * u * u * u);
  r.qd = t < d ? Eigen::Vector3d(dq * (6 * u - 6 * u * u) / d) : Eigen::Vector3d::Zero();
  r.qdd = t < d ? Eigen::Vector3d(dq * (6 - 12 * u) / (d * d)) : Eigen::Vector3d::Zero();
  return r;
}

// The arm's true motion under torques τ plus a disturbance force, semi-implicit Euler at h.
void plant(const ArmDynamics& d, ArmState& s, const Eigen::Vector3d& tau,
           const Eigen::Vector3d& disturbance, double h) {
  const ArmModel m = ArmModel::at(d, s);
  const Eigen::Vector3d qdd = (tau + disturbance - m.bias).cwiseQuotient(m.mass);
  s.qd += h * qdd;
  s.q += h * s.qd;
}

}  // namespace

TEST(ArmNmpc, GainsMinimiseThePredictedCost) {
  const Config c = default_config();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const double tau : {0.05, 0.1, 0.4}) {
    const ArmNmpc law(c.dynamics, tau, 0, 0.01);
    EXPECT_DOUBLE_EQ(law.k1(), 10 / (3 * tau * tau));
    EXPECT_DOUBLE_EQ(law.k2(), 5 / (2 * tau));
    for (int n = 0; n < 5; ++n) {
      const double e = 0.01 * u(rng), ed = 0.05 * u(rng);
      // κ is quadratic in a: its minimum from three samples.
      const double a0 = -law.k1() * e - law.k2() * ed, h = 1.0;
      const double fm = predicted_cost(e, ed, a0 - h, tau), f0 = predicted_cost(e, ed, a0, tau),
                   fp = predicted_cost(e, ed, a0 + h, tau);
      const double argmin = a0 - h * (fp - fm) / (2 * (fp - 2 * f0 + fm));
      EXPECT_NEAR(argmin, a0, 1e-6 * (1 + std::abs(a0))) << tau;
    }
  }
}

TEST(ArmNmpc, ModelMatchesTheRecursiveNewtonEuler) {
  Config c = default_config();
  c.dynamics.r_com = 0.03;
  const kinematics::NewtonEuler rne = kinematics::arm_dynamics(c);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 50; ++n) {
    ArmState s;
    s.q = {u(rng), 0.05 + 0.05 * u(rng), 0.175 + 0.1 * u(rng)};
    s.qd = {u(rng), 0.02 * u(rng), 0.02 * u(rng)};
    const ArmModel m = ArmModel::at(c.dynamics, s);
    const Eigen::MatrixXd b = rne.mass_matrix(s.q);
    const Eigen::VectorXd bias = rne.coriolis(s.q, s.qd) + rne.gravity(s.q);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(m.mass[i], b(i, i), 1e-9);
      EXPECT_NEAR(m.bias[i], bias[i], 1e-9);
      for (int j = 0; j < 3; ++j)
        if (i != j) {
          EXPECT_NEAR(b(i, j), 0.0, 1e-9);  // B is diagonal for this arm
        }
    }
  }
}

// On the exact model, a cubic move of all three joints is tracked to a small error; a
// constant disturbance force leaves a steady error without the uncertainty estimate and
// none with it.
TEST(ArmNmpc, TracksAndItsUncertaintyEstimateRemovesAConstantDisturbance) {
  const Config c = default_config();
  const double T = 0.01, h = 1e-3;
  const Eigen::Vector3d q0(0, 0.05, 0.175), q1(0.25, 0.07, 0.195);
  const Eigen::Vector3d push(0.05, 1.0, -0.8);  // [N·m, N, N]
  const auto run = [&](double observer, const Eigen::Vector3d& disturbance) {
    ArmNmpc law(c.dynamics, 0.1, observer, T);
    ArmState s;
    s.q = q0;
    double worst = 0;
    Eigen::Vector3d tau = Eigen::Vector3d::Zero();
    for (int k = 0; k < 20000; ++k) {  // 20 s: the move in 10 s, then holding
      const double t = k * h;
      if (k % 10 == 0) tau = law.torques(s, cubic(q0, q1, 10, t));
      plant(c.dynamics, s, tau, disturbance, h);
      if (t < 10) worst = std::max(worst, (s.q - cubic(q0, q1, 10, t).q).cwiseAbs().maxCoeff());
    }
    return std::make_pair(worst, (s.q - q1).cwiseAbs().maxCoeff());
  };
  const auto [track, end] = run(5.0, Eigen::Vector3d::Zero());
  EXPECT_LT(track, 4.7e-5);  // measured 37.5 µm (or µrad) at worst
  EXPECT_LT(end, 1e-12);     // exact to the rounding (1e-17)
  const auto [track_d, end_d] = run(0.0, push);  // no estimate: a steady error
  EXPECT_GT(end_d, 8.9e-3);  // measured 11.1 mm
  const auto [track_e, end_e] = run(5.0, push);  // with it: gone
  EXPECT_LT(end_e, 1e-12);   // exact to the rounding (2e-16)
  EXPECT_LT(track_e, track_d);  // measured 8.3 against 13.8 mm
}

// Holding against a constant drift (a joint that creeps under load): the proportional part
// alone leaves the error drift/kp, the integral removes it.
TEST(ArmPi, IntegralRemovesAStandingError) {
  const Eigen::Vector3d drift(0.002, 0.0005, -0.0005);  // [rad/s, m/s, m/s]
  const auto hold = [&](double ki) {
    ArmPi pi(5.0, ki, 0.01);
    ArmState s;
    s.q = {0.1, 0.05, 0.2};
    ArmReference r;
    r.q = s.q;
    for (int k = 0; k < 3000; ++k) s.q += (pi.rates(s, r) - drift) * 0.01;  // 30 s
    return Eigen::Vector3d(r.q - s.q);
  };
  const Eigen::Vector3d p_only = hold(0.0), pi = hold(2.0);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(p_only[j], drift[j] / 5.0, 1e-9);  // kp·e = drift
  EXPECT_LT(pi.cwiseAbs().maxCoeff(), 1.2e-9);  // measured 0.97 nm (or nrad): decaying
}
