#include "mmprint/drivers/md25_interface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmprint::drivers {

Md25Interface::Md25Interface(const Config& c, Rounding rounding)
    : carry_(rounding == Rounding::carried),
      half_track_(0.5 * c.platform.track_width),
      // A step is md25.speed_per_step when the boards regulate; unregulated, a byte is a duty
      // that also carries the loads (eq. 37: a held arm's weight), not a speed: no silence is
      // judged.
      counts_per_step_(c.md25.regulation != 0
                           ? c.md25.speed_per_step * c.motor.encoder_counts / (2 * std::numbers::pi)
                           : 0.0),
      ramp_(c.md25.acceleration / 0.025),
      stale_(std::max(0.05, 3 / c.control.rate_hz)) {
  settings_.acceleration = static_cast<std::uint8_t>(c.md25.acceleration);
  settings_.regulation = c.md25.regulation != 0;
  settings_.timeout = c.md25.timeout != 0;
  constexpr double kTwoPi = 2 * std::numbers::pi;
  // K_r of each motor: the joint rate's output-shaft speed (eq. 38).
  reduction_ = {1 / c.platform.wheel_radius, 1 / c.platform.wheel_radius, c.drive.worm_ratio,
                kTwoPi / c.drive.lead_z, kTwoPi / c.drive.lead_r};
  const double k_s = c.motor.voltage / c.motor.no_load_speed;
  const double r_a = c.motor.voltage / c.motor.stall_current;
  const double steps_per_volt = 128 / c.motor.voltage;  // the duty's full scale
  for (int i = 0; i < kMotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (settings_.regulation) {
      steps_per_rate_[k] = reduction_[k] / c.md25.speed_per_step;
    } else {  // eq. 37: V = R_a·τ/(K_s·K_r) + K_s·K_r·q'
      steps_per_rate_[k] = steps_per_volt * k_s * reduction_[k];
      steps_per_load_[k] = i < kRotMotor ? 0.0 : steps_per_volt * r_a / (k_s * reduction_[k]);
    }
  }
  const double n = c.motor.encoder_counts;
  per_count_ = {kTwoPi * c.platform.wheel_radius / n, kTwoPi * c.platform.wheel_radius / n,
                kTwoPi / (n * c.drive.worm_ratio), c.drive.lead_z / n, c.drive.lead_r / n};
}

std::uint8_t Md25Interface::byte_of_steps(double x, bool* clamped) {
  // Rounded half away from zero (std::round) without the library call: |x| is far below 2^52
  // whenever the byte is in range, and out of range it is clamped anyway.
  const bool out = !(x > -128.5 && x < 127.5);  // NaN counts as out of range
  *clamped = out;
  if (out) return std::isnan(x) ? std::uint8_t{128} : (x < 0 ? std::uint8_t{0} : std::uint8_t{255});
  const auto steps = static_cast<int>(x + (x < 0 ? -0.5 : 0.5));
  return static_cast<std::uint8_t>(128 + steps);
}

MotorCommand Md25Interface::command(const JointCommand& c) {
  const std::array<double, kMotors> rate = joint_rates(c.eta);
  MotorCommand out;
  clamped_ = 0;
  for (int i = 0; i < kMotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double steps = steps_per_rate_[k] * rate[k];
    if (!settings_.regulation && i >= kRotMotor)
      steps += steps_per_load_[k] * c.loads[i - kRotMotor];
    bool clamped = false;
    if (carry_ && std::abs(steps) >= 1) {
      const double wanted = std::copysign(std::max(1.0, std::abs(steps + residual_[k])), steps);
      out.beta[k] = byte_of_steps(wanted, &clamped);
      residual_[k] = clamped ? 0.0 : steps + residual_[k] - (static_cast<int>(out.beta[k]) - 128);
    } else {
      out.beta[k] = byte_of_steps(steps, &clamped);
      residual_[k] = 0;
    }
    clamped_ += clamped ? 1 : 0;
    steps_[k] = static_cast<int>(out.beta[k]) - 128;
  }
  return out;
}

std::array<double, kMotors> Md25Interface::joint_rates(const QuasiVelocity& eta) const {
  // The wheels' rims turn with v ∓ ω·track/2, the arm's motors with their joints' rates.
  return {eta[0] - half_track_ * eta[1], eta[0] + half_track_ * eta[1], eta[2], eta[3], eta[4]};
}

std::array<double, kMotors> Md25Interface::motor_speeds(const QuasiVelocity& eta) const {
  std::array<double, kMotors> out = joint_rates(eta);
  for (std::size_t k = 0; k < kMotors; ++k) out[k] *= reduction_[k];
  return out;
}

void Md25Interface::reset(const Telemetry& t) {
  last_ = t.encoders;
  counts_ = {};
  residual_ = {};
  steps_ = {};
  applied_ = {};
  asked_ = {};
  quiet_ = {};
  last_time_ = t.time;
}

Md25Interface::Silence Md25Interface::silence(int motor) const {
  const auto k = static_cast<std::size_t>(motor);
  return {motor, asked_[k], quiet_[k], currents_[k]};
}

JointReading Md25Interface::reading(const Telemetry& t) {
  JointReading r;
  r.time = t.time;
  const double dt = std::max(0.0, t.time - last_time_);
  last_time_ = t.time;
  // A reading long after the one before: the link stalled, and the board may have stopped its
  // motors meanwhile (the bridge's watchdog): what the bytes asked for is not known — the
  // silences start again, from a board at rest.
  const bool stale = dt > stale_;
  for (std::size_t k = 0; k < kMotors; ++k) {
    // The difference modulo 2³²: right across a wrap of the 32-bit counter.
    const auto moved = static_cast<std::int32_t>(static_cast<std::uint32_t>(t.encoders[k]) -
                                                 static_cast<std::uint32_t>(last_[k]));
    counts_[k] += moved;
    last_[k] = t.encoders[k];
    // The bytes of the period just ended, as the board ramps to them.
    const double before = stale ? 0.0 : applied_[k], to = steps_[k];
    applied_[k] = stale         ? 0.0
                  : before < to ? std::min(to, before + ramp_ * dt)
                                : std::max(to, before - ramp_ * dt);
    if (moved != 0 || stale) {
      asked_[k] = quiet_[k] = 0;
    } else {
      asked_[k] += 0.5 * (before + applied_[k]) * counts_per_step_ * dt;
      quiet_[k] += dt;
    }
  }
  currents_ = t.currents;
  r.wheel = {static_cast<double>(counts_[0]) * per_count_[0],
             static_cast<double>(counts_[1]) * per_count_[1]};
  for (int j = 0; j < 3; ++j)
    r.arm[j] = static_cast<double>(counts_[static_cast<std::size_t>(2 + j)]) *
               per_count_[static_cast<std::size_t>(2 + j)];
  r.battery = t.battery;
  r.currents = t.currents;
  return r;
}

}  // namespace mmprint::drivers
