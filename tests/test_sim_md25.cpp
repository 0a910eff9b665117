// The simulated EMG30 and MD25 against their datasheets and the laws they obey: the no-load
// and stall points, the energy balance of the motor, the encoder's 360 counts per turn, the
// MD25's byte modes, its acceleration ramp (steps every 25 ms), the 2-s timeout, the 32-bit
// encoder registers and the speed regulation under load.
#include <numbers>
#include <gtest/gtest.h>

#include <cmath>

#include "mmprint/core/config.hpp"
#include "mmprint/sim/md25.hpp"

using namespace mmprint;
using namespace mmprint::sim;

namespace {

constexpr double kPi = std::numbers::pi;

Emg30Params emg30() {
  const Config c = default_config();
  return Emg30Params::from(c.motor, c.sim.motor);
}

// The board's own speed step, as the simulated robot gives it.
double true_step(const Config& c) { return c.md25.speed_per_step * (1 + c.sim.md25.speed_per_step_error); }

Md25 board() {
  const Config c = default_config();
  return Md25(emg30(), c.motor, c.sim.md25, true_step(c));
}

void run(Md25& m, double seconds, double load1 = 0, double load2 = 0) {
  for (double t = 0; t < seconds - 1e-12; t += 1e-3) m.step(1e-3, load1, load2);
}

}  // namespace

TEST(Emg30, NoLoadAndStallPointsOfTheDatasheet) {
  const Config c = default_config();
  Emg30 m(emg30());
  for (int k = 0; k < 2000; ++k) m.step(1e-3, c.motor.voltage, 0);  // 2 s at 12 V
  EXPECT_NEAR(m.speed(), c.motor.no_load_speed, 1e-3 * c.motor.no_load_speed);  // 216 rpm
  EXPECT_NEAR(m.current(), c.sim.motor.no_load_current, 1e-3);                   // 150 mA
  // At the rated torque (1.5 kg·cm) the datasheet says 170 rpm and 530 mA; a linear motor
  // through its no-load and stall points passes 189 rpm and 440 mA there — the datasheet's
  // points are not on one straight line, and the model keeps the two ends.
  Emg30 r(emg30());
  for (int k = 0; k < 2000; ++k) r.step(1e-3, c.motor.voltage, c.motor.rated_torque);
  EXPECT_NEAR(r.speed(), c.motor.rated_speed, 0.12 * c.motor.rated_speed);
  EXPECT_NEAR(r.current(), 0.53, 0.2 * 0.53);
  // Just below the stall torque K·V/R (less the friction) it creeps: the current is the
  // datasheet's stall current V/R.
  const Emg30Params p = emg30();
  const double stall = p.k * c.motor.voltage / p.resistance - p.coulomb;
  Emg30 s(p);
  for (int k = 0; k < 3000; ++k) s.step(1e-3, c.motor.voltage, k < 1000 ? 0.0 : stall - 1e-3);
  EXPECT_NEAR(s.speed(), 0.0, 0.05);  // 1e-3 N·m short of stall: (1e-3)/(K²/R + b) rad/s
  EXPECT_GT(s.speed(), 0.0);
  EXPECT_NEAR(s.current(), c.motor.stall_current, 0.01 * c.motor.stall_current);
}

// Energy in = copper loss + friction loss + load work + kinetic and magnetic energy.
TEST(Emg30, EnergyBalanceOverATransient) {
  const Emg30Params p = emg30();
  Emg30 m(p);
  double in = 0, copper = 0, friction = 0, work = 0;
  const double h = 1e-5;
  for (int k = 0; k < 60000; ++k) {  // 0.6 s: start, a load step, a voltage reversal
    const double t = k * h;
    const double v = t < 0.4 ? 9.0 : -6.0, load = t > 0.2 ? 0.05 : 0.0;
    const double i0 = m.current(), w0 = m.speed();
    m.step(h, v, load);
    const double i = 0.5 * (i0 + m.current()), w = 0.5 * (w0 + m.speed());
    in += v * i * h;
    copper += p.resistance * i * i * h;
    friction += (p.coulomb * std::abs(w) + p.viscous * w * w) * h;
    work += load * w * h;
  }
  const double stored = 0.5 * p.inertia * m.speed() * m.speed() +
                        0.5 * p.inductance * m.current() * m.current();
  EXPECT_NEAR(in, copper + friction + work + stored, 0.01 * in);
}

TEST(Emg30, EncoderCounts360PerOutputTurn) {
  Emg30 m(emg30());
  while (m.angle() < 10 * 2 * kPi) m.step(1e-4, 6.0, 0);
  const double turns = m.angle() / (2 * kPi);
  EXPECT_EQ(m.counts(), static_cast<std::int64_t>(std::floor(turns * 360)));
  EXPECT_GE(m.counts(), 3600);
  Emg30 back(emg30());
  back.step(0.02, -6.0, 0);
  EXPECT_LT(back.counts(), 0);  // backwards counts down (floor: the first edge is −1)
}

TEST(Md25, ModesZeroAndOneMapTheBytes) {
  Md25 m = board();
  m.write(14, 10);
  m.write(0, 255);
  m.write(1, 0);
  EXPECT_EQ(m.target_speed(0), 127);
  EXPECT_EQ(m.target_speed(1), -128);
  m.write(0, 128);
  EXPECT_EQ(m.target_speed(0), 0);
  m.write(15, 1);  // signed bytes
  m.write(0, 127);
  m.write(1, 0x80);
  EXPECT_EQ(m.target_speed(0), 127);
  EXPECT_EQ(m.target_speed(1), -128);
  m.write(1, 0);
  EXPECT_EQ(m.target_speed(1), 0);
  m.write(15, 2);  // turn mode: not modelled, the motors stop
  EXPECT_EQ(m.target_speed(0), 0);
}

// The documented example: acceleration 5, from stop to 255 (127 steps) takes ⌈127/5⌉ = 26
// steps of 25 ms.
TEST(Md25, AccelerationRampStepsEvery25ms) {
  Md25 m = board();
  m.write(0, 255);
  int changes = 0, last = 0;
  double reached = -1;
  for (int k = 1; k <= 1000; ++k) {
    m.step(1e-3, 0, 0);
    if (m.applied_speed(0) != last) {
      ++changes;
      EXPECT_EQ(m.applied_speed(0) - last, std::min(5, 127 - last));
      EXPECT_EQ(k % 25, 0) << "a step between the 25-ms ticks";
      last = m.applied_speed(0);
      if (last == 127 && reached < 0) reached = k * 1e-3;
    }
  }
  EXPECT_EQ(changes, 26);
  EXPECT_NEAR(reached, 26 * 0.025, 1e-9);
}

TEST(Md25, TwoSecondTimeoutStopsTheMotors) {
  Md25 m = board();
  m.write(14, 10);
  m.write(0, 200);
  run(m, 1.9);
  EXPECT_GT(m.motor(0).speed(), 5.0);
  run(m, 0.2);  // 2.1 s without an access
  EXPECT_TRUE(m.timed_out());
  EXPECT_EQ(m.target_speed(0), 0);
  run(m, 1.0);
  EXPECT_EQ(m.motor(0).speed(), 0.0);
  // With the timeout off, it keeps running.
  Md25 n = board();
  n.write(16, 0x32);
  n.write(0, 200);
  run(n, 3.0);
  EXPECT_FALSE(n.timed_out());
  EXPECT_GT(n.motor(0).speed(), 5.0);
  // Any access restarts the timer.
  Md25 r = board();
  r.write(0, 200);
  for (int k = 0; k < 5; ++k) {
    run(r, 1.5);
    r.read(10);
  }
  EXPECT_FALSE(r.timed_out());
}

TEST(Md25, EncoderRegistersAreBigEndianAndCapturedOnTheFirstByte) {
  Md25 m = board();
  m.write(16, 0x31);
  m.write(0, 0);  // full reverse
  m.write(1, 255);
  run(m, 1.0);
  const auto value = [&](int first) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | m.read(first + k);
    return static_cast<std::int32_t>(v);
  };
  const std::int32_t e1 = value(2), e2 = value(6);
  EXPECT_EQ(e1, m.encoder(0));
  EXPECT_LT(e1, -500);  // about 0.8 s at full speed: 3.6 turns
  EXPECT_GT(e2, 500);
  // The capture holds while the motor turns on: bytes 3–5 belong to the captured count.
  m.read(2);
  const auto captured = static_cast<std::uint32_t>(m.encoder(0));
  run(m, 0.1);
  ASSERT_NE(static_cast<std::uint32_t>(m.encoder(0)), captured);  // it moved on
  EXPECT_EQ(m.read(3), static_cast<std::uint8_t>(captured >> 16));
  EXPECT_EQ(m.read(4), static_cast<std::uint8_t>(captured >> 8));
  EXPECT_EQ(m.read(5), static_cast<std::uint8_t>(captured));
  m.write(16, 0x20);  // reset
  EXPECT_EQ(m.encoder(0), 0);
  EXPECT_EQ(value(2), 0);
}

TEST(Md25, BatteryAndCurrentRegisters) {
  const Config c = default_config();
  Md25 m = board();
  EXPECT_EQ(m.read(10), static_cast<std::uint8_t>(std::lround(c.sim.md25.battery_voltage * 10)));
  m.write(14, 10);
  m.write(0, 255);
  run(m, 1.0, 0.1, 0);  // loaded motor 1
  EXPECT_LT(m.battery_voltage(), c.sim.md25.battery_voltage);  // sags under load
  const double amps = m.read(11) / 10.0;
  EXPECT_NEAR(amps, std::abs(m.motor(0).current()), 0.05 + 1e-9);
  EXPECT_GT(amps, 0.25);  // (0.1 N·m + friction)/K
  EXPECT_EQ(m.read(12), 0);  // motor 2 at rest, no current
  EXPECT_EQ(m.read(13), Md25::kRevision);
}

// Under load the regulator raises the duty until the byte's speed is reached (its steps times
// the board's speed per step); without it the byte is a duty, and the motor slows down with
// the load.
TEST(Md25, SpeedRegulationHoldsTheByteSpeedUnderLoad) {
  const Config c = default_config();
  const double wanted = 64 * true_step(c);  // byte 192
  Md25 reg = board(), open = board(), idle = board();
  open.write(16, 0x30);
  idle.write(16, 0x30);
  for (Md25* m : {&reg, &open, &idle}) {
    m->write(16, 0x32);  // no timeout: nothing else talks to the board here
    m->write(14, 10);
    m->write(0, 192);
    run(*m, 3.0, m == &idle ? 0.0 : 0.1, 0);
  }
  EXPECT_NEAR(reg.motor(0).speed(), wanted, 0.03 * wanted);
  // 0.1 N·m is two thirds of the rated torque: measured 9.58 rad/s loaded, 11.47 unloaded.
  EXPECT_LT(open.motor(0).speed(), 0.87 * idle.motor(0).speed());
  EXPECT_GT(reg.duty(0), open.duty(0));
  EXPECT_NEAR(open.duty(0), 0.5, 1e-12);  // unregulated: the byte's duty, whatever the load
}
