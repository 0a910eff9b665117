#include "mmprint/sim/md25.hpp"

#include <numbers>
#include <algorithm>
#include <cmath>

namespace mmprint::sim {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr int kSpeed1 = 0, kSpeed2 = 1, kEnc1 = 2, kEnc2 = 6, kVolts = 10, kCurrent1 = 11,
              kCurrent2 = 12, kRevisionReg = 13, kAccel = 14, kMode = 15, kCommand = 16;
}  // namespace

Md25::Md25(const Emg30Params& motor1, const Emg30Params& motor2, const MotorConfig& rated,
           const SimMd25Config& config, double speed_per_step)
    : motors_{Emg30(motor1), Emg30(motor2)},
      rated_(rated),
      c_(config),
      speed_per_step_(speed_per_step),
      battery_(config.battery_voltage) {
  reg_[kSpeed1] = reg_[kSpeed2] = 128;  // mode 0: stop
  reg_[kAccel] = 5;
  reg_[kMode] = 0;
  reg_[kRevisionReg] = kRevision;
}

int Md25::target_speed(int i) const {
  const std::uint8_t b = reg_[static_cast<std::size_t>(i == 0 ? kSpeed1 : kSpeed2)];
  switch (reg_[kMode]) {
    case 0: return static_cast<int>(b) - 128;
    case 1: return static_cast<int>(static_cast<std::int8_t>(b));
    default: return 0;  // the turn modes are not modelled
  }
}

std::int32_t Md25::encoder(int i) const {
  const auto k = static_cast<std::size_t>(i);
  // The board's counter is 32 bits: it wraps (two's complement) after 2^31 counts.
  return static_cast<std::int32_t>(
      static_cast<std::uint32_t>(motors_[k].counts() - encoder_zero_[k]));
}

void Md25::write(int reg, std::uint8_t value) {
  since_access_ = 0;
  timed_out_ = false;
  switch (reg) {
    case kSpeed1:
    case kSpeed2:
      reg_[static_cast<std::size_t>(reg)] = value;
      break;
    case kAccel:
      reg_[kAccel] = std::clamp<std::uint8_t>(value, 1, 10);
      break;
    case kMode:
      if (value <= 3) reg_[kMode] = value;
      break;
    case kCommand:
      switch (value) {
        case 0x20:
          for (int i = 0; i < 2; ++i)
            encoder_zero_[static_cast<std::size_t>(i)] = motors_[static_cast<std::size_t>(i)].counts();
          break;
        case 0x30: regulation_ = false; break;
        case 0x31: regulation_ = true; break;
        case 0x32: timeout_enabled_ = false; break;
        case 0x33: timeout_enabled_ = true; break;
        default: break;  // the address-change sequence and unknown commands: no effect here
      }
      break;
    default:
      break;  // read-only registers ignore writes
  }
}

std::uint8_t Md25::read(int reg) {
  since_access_ = 0;
  timed_out_ = false;
  const auto byte_of = [](std::int32_t v, int k) {  // k = 0: the highest byte
    return static_cast<std::uint8_t>(static_cast<std::uint32_t>(v) >> (8 * (3 - k)));
  };
  if (reg == kEnc1) captured_[0] = encoder(0);
  if (reg == kEnc2) captured_[1] = encoder(1);
  if (reg >= kEnc1 && reg < kEnc1 + 4) return byte_of(captured_[0], reg - kEnc1);
  if (reg >= kEnc2 && reg < kEnc2 + 4) return byte_of(captured_[1], reg - kEnc2);
  const auto tenths = [](double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * 10), 0L, 255L));
  };
  switch (reg) {
    case kVolts: return tenths(battery_);
    case kCurrent1: return tenths(std::abs(motors_[0].current()));
    case kCurrent2: return tenths(std::abs(motors_[1].current()));
    case kCommand: return 0;
    default: return reg >= 0 && reg < kRegisters ? reg_[static_cast<std::size_t>(reg)] : 0;
  }
}

void Md25::regulate(double dt) {
  // The byte's speed: its steps times the board's speed per step.
  for (std::size_t i = 0; i < 2; ++i) {
    const std::int64_t counts = motors_[i].counts();
    const double measured = static_cast<double>(counts - last_counts_[i]) * kTwoPi /
                            (motors_[i].params().counts_per_rev * dt);
    last_counts_[i] = counts;
    if (!regulation_) {
      correction_[i] = 0;
      continue;
    }
    const double wanted = applied_[i] * speed_per_step_;
    if (applied_[i] == 0) {
      correction_[i] = 0;  // stop means no power
      continue;
    }
    correction_[i] += c_.regulation_gain * dt * (wanted - measured) / rated_.no_load_speed;
    correction_[i] = std::clamp(correction_[i], -1.0, 1.0);
  }
}

void Md25::step(double dt, double load1, double load2) {
  if (!(dt > 0)) return;
  // The timeout: no bus access for 2 s sets both speeds to stop.
  since_access_ += dt;
  if (timeout_enabled_ && !timed_out_ && since_access_ >= kTimeout) {
    timed_out_ = true;
    reg_[kSpeed1] = reg_[kSpeed2] = reg_[kMode] == 1 ? 0 : 128;
  }
  // The acceleration ramp: every 25 ms the applied speed moves towards the target by the
  // acceleration register's number of steps.
  since_ramp_ += dt;
  while (since_ramp_ >= kStepPeriod) {
    since_ramp_ -= kStepPeriod;
    for (int i = 0; i < 2; ++i) {
      int& a = applied_[static_cast<std::size_t>(i)];
      const int t = target_speed(i), step = reg_[kAccel];
      a = a < t ? std::min(t, a + step) : std::max(t, a - step);
    }
  }
  since_regulation_ += dt;
  if (since_regulation_ >= c_.regulation_period) {
    regulate(since_regulation_);
    since_regulation_ = 0;
  }
  // The bridge: duty times the battery voltage, which sags with the current drawn.
  const double loads[2] = {load1, load2};
  double drawn = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    duty_[i] = std::clamp(applied_[i] / 128.0 + correction_[i], -1.0, 1.0);
    motors_[i].step(dt, duty_[i] * battery_, loads[i]);
    drawn += std::abs(duty_[i] * motors_[i].current());  // battery current of a PWM bridge
  }
  battery_ = c_.battery_voltage - c_.battery_resistance * drawn;
}

}  // namespace mmprint::sim
