// The MD25 hardware interface (the thesis' motor model, eq. 37–40): joint
// rates to speed bytes with the boards' regulation on, eq. 37's voltage as duty with it off,
// counts to joint travel across the counters' wrap; and the arm's closed-form loads against
// the recursive Newton–Euler of the kinematics library.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mmprint/control/arm_loads.hpp"
#include "mmprint/drivers/md25_interface.hpp"
#include "mmprint/kinematics/newton_euler.hpp"

using namespace mmprint;
using namespace mmprint::drivers;

namespace {
JointCommand rates(const QuasiVelocity& eta,
                   const Eigen::Vector3d& loads = Eigen::Vector3d::Zero()) {
  return {eta, loads};
}
// The vertical axis held against gravity, at rest.
Eigen::Vector3d holding(const Config& c) {
  return {0, (c.dynamics.z_mass + c.dynamics.r_mass) * 9.81, 0};
}
}  // namespace

TEST(Md25Interface, RegulatedByteIsOffsetBinaryOfTheSpeed) {
  const Config c = default_config();
  Md25Interface m(c);
  ASSERT_TRUE(m.regulated());
  QuasiVelocity eta = QuasiVelocity::Zero();
  for (const auto b : m.command(rates(eta)).beta) EXPECT_EQ(b, 128);
  // 10 steps of the revolute motor: rot' = 10·0.16/worm gives β = 138 (eq. 40 in MD25 mode 0).
  eta[2] = 10 * c.md25.speed_per_step / c.drive.worm_ratio;
  EXPECT_EQ(m.command(rates(eta)).beta[kRotMotor], 138);
  eta[2] = -eta[2];
  EXPECT_EQ(m.command(rates(eta)).beta[kRotMotor], 118);
  // Wheels: v − ω·b/2 and v + ω·b/2 over the wheel radius; turning on the spot (v = 0) gives
  // bytes symmetric about 128.
  eta.setZero();
  eta[1] = 0.5;
  const auto b = m.command(rates(eta)).beta;
  EXPECT_EQ(b[kLeftWheel] + b[kRightWheel], 256);
  EXPECT_LT(b[kLeftWheel], 128);
  const double steps =
      0.5 * c.platform.track_width / 2 / c.platform.wheel_radius / c.md25.speed_per_step;
  EXPECT_EQ(b[kRightWheel], 128 + static_cast<int>(std::lround(steps)));
  // The speed per step is the configuration's, for every motor.
  Config fast = c;
  fast.md25.speed_per_step = 2 * c.md25.speed_per_step;
  Md25Interface f(fast);
  eta.setZero();
  eta[2] = 10 * c.md25.speed_per_step / c.drive.worm_ratio;
  EXPECT_EQ(f.command(rates(eta)).beta[kRotMotor], 133);
  EXPECT_EQ(m.motor_speeds(eta)[kRotMotor], eta[2] * c.drive.worm_ratio);
}

TEST(Md25Interface, RegulatedByteCarriesNoTorque) {
  // With the regulation on the byte is a speed: holding the arm against gravity at rest asks
  // for a stop, whatever the load (the board's regulator holds the speed).
  const Config c = default_config();
  Md25Interface m(c);
  const MotorCommand still = m.command(rates(QuasiVelocity::Zero(), holding(c)));
  for (const auto b : still.beta) EXPECT_EQ(b, 128);
}

TEST(Md25Interface, UnregulatedByteIsEquation37AsDuty) {
  Config c = default_config();
  c.md25.regulation = 0;
  Md25Interface m(c);
  EXPECT_FALSE(m.regulated());
  EXPECT_FALSE(m.settings().regulation);
  // At rest against gravity: V = R_a·τ_m/K_s with τ_m = F·lead/2π; the duty 128·V/V_rated.
  const double k_s = c.motor.voltage / c.motor.no_load_speed;
  const double r_a = c.motor.voltage / c.motor.stall_current;
  const double tau = holding(c)[1] * c.drive.lead_z / (2 * std::numbers::pi);
  const double volts = r_a * tau / k_s;
  const MotorCommand still = m.command(rates(QuasiVelocity::Zero(), holding(c)));
  EXPECT_EQ(still.beta[kZMotor], 128 + std::lround(128 * volts / c.motor.voltage));
  EXPECT_GT(still.beta[kZMotor], 128);  // 0.6 of a step here: the load asks for more voltage
  EXPECT_EQ(still.beta[kRotMotor], 128);
  // In motion, no load: K_s·ω_m as duty.
  QuasiVelocity eta = QuasiVelocity::Zero();
  eta[4] = 0.01;  // r_q' [m/s]
  const double omega = eta[4] * 2 * std::numbers::pi / c.drive.lead_r;
  EXPECT_EQ(m.command(rates(eta)).beta[kRMotor],
            128 + std::lround(128 * k_s * omega / c.motor.voltage));
}

TEST(Md25Interface, CarriedBytesAverageTheSpeedAskedFor) {
  // 1.3 steps, then 2.75, for 1 s each: each byte rounds, the next carries what it rounded
  // off — the bytes' mean is the speed to the step's hundredth, where rounding alone gives 1
  // and 3. The nearest rounding (a closed loop's) carries nothing.
  const Config c = default_config();
  Md25Interface carried(c, Md25Interface::Rounding::carried), nearest(c);
  QuasiVelocity eta = QuasiVelocity::Zero();
  for (const double steps : {1.3, 2.75, -1.6}) {
    eta[2] = steps * c.md25.speed_per_step / c.drive.worm_ratio;
    int sum = 0, lo = 255, hi = 0;
    for (int k = 0; k < 100; ++k) {
      const int b = carried.command(rates(eta)).beta[kRotMotor];
      sum += b - 128;
      lo = std::min(lo, b);
      hi = std::max(hi, b);
      EXPECT_EQ(nearest.command(rates(eta)).beta[kRotMotor], 128 + std::lround(steps));
    }
    EXPECT_NEAR(sum / 100.0, steps, 0.01);
    EXPECT_LE(hi - lo, 1);  // neighbouring bytes only
  }
  // Below a step a carried byte is a plain one: it never flickers to a stop while moving (a
  // board's regulator starts from rest at each stop), and a stop carries nothing on.
  for (const double steps : {0.3, 0.7, 0.0, 1.2}) {
    eta[2] = steps * c.md25.speed_per_step / c.drive.worm_ratio;
    EXPECT_EQ(carried.command(rates(eta)).beta[kRotMotor], 128 + std::lround(steps)) << steps;
  }
}

TEST(Md25Interface, SaturatesAndSaysSo) {
  const Config c = default_config();
  Md25Interface m(c);
  QuasiVelocity eta = QuasiVelocity::Zero();
  eta[0] = 10;  // [m/s] far beyond the wheels
  MotorCommand out = m.command(rates(eta));
  EXPECT_EQ(out.beta[kLeftWheel], 255);
  EXPECT_EQ(out.beta[kRightWheel], 255);
  EXPECT_EQ(m.clamped(), 2);
  eta[0] = -10;
  out = m.command(rates(eta));
  EXPECT_EQ(out.beta[kLeftWheel], 0);
  EXPECT_EQ(m.clamped(), 2);
  eta[0] = std::nan("");
  out = m.command(rates(eta));
  EXPECT_EQ(out.beta[kLeftWheel], 128);  // never a wild byte
  EXPECT_EQ(m.clamped(), 2);
  out = m.command(rates(QuasiVelocity::Zero()));
  EXPECT_EQ(m.clamped(), 0);
}

TEST(Md25Interface, CountsBecomeJointTravelAcrossTheWrap) {
  const Config c = default_config();
  Md25Interface m(c);
  Telemetry t;
  t.encoders = {2147483000, -5, 0, 100, 0};  // the left wheel's counter 647 short of its top
  m.reset(t);
  t.time = 0.01;
  t.encoders = {static_cast<std::int32_t>(2147483000u + 2591u), -365, 3600, 460, -360};
  t.battery = 12.3;
  ASSERT_LT(t.encoders[0], 0);  // it wrapped
  const JointReading r = m.reading(t);
  const double n = c.motor.encoder_counts;
  const double wheel = 2 * std::numbers::pi * c.platform.wheel_radius / n;
  EXPECT_DOUBLE_EQ(r.wheel[0], 2591 * wheel);
  EXPECT_DOUBLE_EQ(r.wheel[1], -360 * wheel);
  EXPECT_DOUBLE_EQ(r.arm[0], 3600 * 2 * std::numbers::pi / (n * c.drive.worm_ratio));
  EXPECT_DOUBLE_EQ(r.arm[1], 360 * c.drive.lead_z / n);
  EXPECT_DOUBLE_EQ(r.arm[2], -360 * c.drive.lead_r / n);
  EXPECT_EQ(r.time, 0.01);
  EXPECT_EQ(r.battery, 12.3);
  // Each reading counts from the reset, not from the reading before.
  t.encoders[3] = 820;
  EXPECT_DOUBLE_EQ(m.reading(t).arm[1], 720 * c.drive.lead_z / n);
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
    const Eigen::Vector3d got = control::arm_loads(c.dynamics, q, qd, qdd);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], ref[i], 1e-9) << "joint " << i << " case " << n;
  }
}
