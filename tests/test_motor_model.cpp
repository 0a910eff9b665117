// The motor model (eq. 37–40 with the errata) and the arm's closed-form loads, against the
// recursive Newton–Euler of the kinematics library.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mmprint/control/motor_model.hpp"
#include "mmprint/kinematics/newton_euler.hpp"

using namespace mmprint;
using namespace mmprint::control;

TEST(MotorModel, ByteIsOffsetBinaryOfTheUnloadedSpeed) {
  const Config c = default_config();
  const MotorModel m(c);
  Eigen::Matrix<double, 5, 1> eta = Eigen::Matrix<double, 5, 1>::Zero();
  for (const auto b : m.betas(eta, Eigen::Vector3d::Zero())) EXPECT_EQ(b, 128);
  // 10 steps of the revolute motor: rot' = 10·0.16/worm; without load β = 138 (ERRATA eq. 40).
  eta[2] = 10 * MotorModel::kBetaStep / c.drive.worm_ratio;
  EXPECT_EQ(m.betas(eta, Eigen::Vector3d::Zero())[kRotMotor], 138);
  eta[2] = -eta[2];
  EXPECT_EQ(m.betas(eta, Eigen::Vector3d::Zero())[kRotMotor], 118);
  // Wheels: v − ω·b/2 and v + ω·b/2 over the wheel radius; turning on the spot (v = 0) gives
  // bytes symmetric about 128.
  eta.setZero();
  eta[1] = 0.5;
  const auto b = m.betas(eta, Eigen::Vector3d::Zero());
  EXPECT_EQ(b[kLeftWheel] + b[kRightWheel], 256);
  EXPECT_LT(b[kLeftWheel], 128);
  const double steps = 0.5 * c.platform.track_width / 2 / c.platform.wheel_radius / MotorModel::kBetaStep;
  EXPECT_EQ(b[kRightWheel], 128 + static_cast<int>(std::lround(steps)));
}

TEST(MotorModel, SaturatesAndSaysSo) {
  const MotorModel m(default_config());
  bool clamped = false;
  EXPECT_EQ(m.beta(1e3, &clamped), 255);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(m.beta(-1e3, &clamped), 0);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(m.beta(std::nan(""), &clamped), 128);  // never a wild byte
  EXPECT_TRUE(clamped);
  EXPECT_EQ(m.beta(0.0, &clamped), 128);
  EXPECT_FALSE(clamped);
}

TEST(MotorModel, LoadAsksForMoreVoltage) {
  const Config c = default_config();
  const MotorModel m(c);
  // eq. 37 at standstill holding the vertical axis against gravity: V = R_a·τ_m/K_s.
  const Eigen::Vector3d loads(0, (c.dynamics.z_mass + c.dynamics.r_mass) * 9.81, 0);
  const MotorVector t = m.torques(loads);
  const double tau = loads[1] * c.drive.lead_z / (2 * 3.14159265358979323846);
  EXPECT_NEAR(t[kZMotor], tau, 1e-12);
  EXPECT_NEAR(m.voltage(0, t[kZMotor]), m.r_a() * tau / m.k_s(), 1e-12);
  EXPECT_NEAR(m.k_s(), c.motor.voltage / c.motor.no_load_speed, 1e-12);
  EXPECT_NEAR(m.r_a(), c.motor.voltage / c.motor.stall_current, 1e-12);
}

TEST(ArmLoads, MatchRecursiveNewtonEuler) {
  Config c = default_config();
  c.dynamics.r_com = 0.03;  // an arm whose centre is off the nozzle axis
  const kinematics::NewtonEuler rne = kinematics::arm_dynamics(c);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d q(u(rng), 0.05 + 0.05 * u(rng), 0.175 + 0.1 * u(rng));
    const Eigen::Vector3d qd(u(rng), 0.02 * u(rng), 0.02 * u(rng));
    const Eigen::Vector3d qdd(3 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    const Eigen::VectorXd ref = rne.torques(q, qd, qdd);
    const Eigen::Vector3d got = arm_loads(c.dynamics, q, qd, qdd);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], ref[i], 1e-9) << "joint " << i << " case " << n;
  }
}

TEST(MotorModel, BytesForAMotionIncludeItsLoads) {
  const Config c = default_config();
  const MotorModel m(c);
  Eigen::Matrix<double, 6, 1> q;
  q << 0, 0, 0, 0.1, 0.05, 0.2;
  Eigen::Matrix<double, 5, 1> eta, before;
  eta << 0.01, 0.02, 0.1, 0.005, -0.004;
  before << 0.01, 0.02, 0.09, 0.004, -0.003;
  const double T = 0.01;
  const auto b = m.betas_for_motion(q, eta, before, T);
  const Eigen::Vector3d loads = arm_loads(c.dynamics, q.tail<3>(), eta.tail<3>(),
                                          (eta.tail<3>() - before.tail<3>()) / T);
  EXPECT_EQ(b, m.betas(eta, loads));
  // Standing still, the vertical screw holds the arm: one step above stop (4.4 N on an 8 mm
  // lead is 5.6 mN·m at the motor, R_a·τ/K_s² ≈ 0.1 rad/s, 0.6 of a step).
  const auto still = m.betas_for_motion(q, Eigen::Matrix<double, 5, 1>::Zero(),
                                        Eigen::Matrix<double, 5, 1>::Zero(), T);
  EXPECT_EQ(still[kZMotor], 129);
  EXPECT_EQ(still[kRotMotor], 128);
}
