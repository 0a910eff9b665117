// An MD25 dual H-bridge board with its two EMG30 motors, at the level of its I2C registers
// (Devantech's MD25 I2C documentation), so that the bridge firmware's emulated bus and the
// in-process simulator drive the same model:
//
//   reg  0  speed1         R/W  mode 0: 0 full reverse … 128 stop … 255 full forward
//   reg  1  speed2         R/W  mode 1: the same bytes read as signed, −128 … 0 … 127
//   reg  2–5  encoder 1    R    32 bits, highest byte first; reading reg 2 captures it
//   reg  6–9  encoder 2    R    the same; reading reg 6 captures it
//   reg 10  battery volts  R    ×10 (125 = 12.5 V)
//   reg 11, 12  currents   R    ×10 (about 1 count per 100 mA)
//   reg 13  revision       R
//   reg 14  acceleration   R/W  1 … 10: the applied speed moves by this many steps every 25 ms
//   reg 15  mode           R/W  0, 1 (2 and 3, speed-and-turn, are not modelled: motors stop)
//   reg 16  command        W    0x20 reset encoders, 0x30/0x31 regulation off/on,
//                               0x32/0x33 the 2-s timeout off/on
//
// The H-bridge puts duty·V_battery on each motor, duty = applied speed/128 (unregulated). With
// speed regulation on (the default), the board measures each motor's speed from its encoder
// and raises the duty until the motor turns at the byte's speed — taken here as the no-load
// byte's steps times `speed_per_step` (the board's own figure: the host's md25.speed_per_step
// with the board's error) — or the duty saturates. With the timeout on (the
// default), 2 s without any bus access sets both speeds to stop. The battery sags with the
// motors' current through its internal resistance.
#pragma once

#include <array>
#include <cstdint>

#include "mmprint/core/config.hpp"
#include "mmprint/sim/emg30.hpp"

namespace mmprint::sim {

class Md25 {
 public:
  static constexpr int kRegisters = 17;
  static constexpr double kStepPeriod = 0.025;  // [s] of the acceleration ramp
  static constexpr double kTimeout = 2.0;       // [s] without bus access: motors stop
  static constexpr std::uint8_t kRevision = 10;

  // speed_per_step [rad/s]: the output-shaft speed the regulator holds per step of the byte.
  Md25(const Emg30Params& motor, const MotorConfig& rated, const SimMd25Config& config,
       double speed_per_step)
      : Md25(motor, motor, rated, config, speed_per_step) {}
  // Each motor with its own parameters (its load's inertia and friction reflected into it).
  Md25(const Emg30Params& motor1, const Emg30Params& motor2, const MotorConfig& rated,
       const SimMd25Config& config, double speed_per_step);

  // The bus side: every access (read or write, any register) restarts the timeout.
  void write(int reg, std::uint8_t value);
  std::uint8_t read(int reg);

  // The plant side: advances by dt [s] with the load torques on the two output shafts [N·m].
  void step(double dt, double load1, double load2);

  const Emg30& motor(int i) const { return motors_[static_cast<std::size_t>(i)]; }
  void set_faults(int i, bool jammed, bool encoder_dead) {  // sim.faults on motor i
    motors_[static_cast<std::size_t>(i)].set_faults(jammed, encoder_dead);
  }
  double duty(int i) const { return duty_[static_cast<std::size_t>(i)]; }  // [−1, 1]
  double battery_voltage() const { return battery_; }                      // [V] under load
  int applied_speed(int i) const { return applied_[static_cast<std::size_t>(i)]; }  // −128…127
  int target_speed(int i) const;  // from the registers
  bool regulation() const { return regulation_; }
  bool timeout_enabled() const { return timeout_enabled_; }
  bool timed_out() const { return timed_out_; }
  std::int32_t encoder(int i) const;  // the 32-bit count the registers show (wraps)

 private:
  void regulate(double dt);
  std::array<Emg30, 2> motors_;
  MotorConfig rated_;
  SimMd25Config c_;
  double speed_per_step_;  // [rad/s]
  std::array<std::uint8_t, kRegisters> reg_{};
  std::array<int, 2> applied_{0, 0};
  std::array<double, 2> duty_{0, 0}, correction_{0, 0};
  std::array<std::int64_t, 2> encoder_zero_{0, 0}, last_counts_{0, 0};
  std::array<std::int32_t, 2> captured_{0, 0};
  double battery_;
  double since_access_ = 0, since_ramp_ = 0, since_regulation_ = 0;
  bool regulation_ = true, timeout_enabled_ = true, timed_out_ = false;
};

}  // namespace mmprint::sim
