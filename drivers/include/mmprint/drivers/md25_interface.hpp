// The robot's hardware interface on the MD25 boards: joint-space commands and readings (SI,
// core/joint_space.hpp) to and from the bridge's bytes and encoder counts — the one place that
// knows both (the controllers work in joint units; the device seam carries bytes).
//
// Command, per motor, the thesis' motor model (eq. 37–40; eq. 40 gives the magnitude only, and
// MD25 mode 0 is offset binary):
//   eq. 38   ω_m = K_r·q'              output-shaft speed from the joint's rate; K_r: the wheels
//                                      1/wheel_radius on v ∓ ω·track/2, the revolute joint the
//                                      worm ratio, each leadscrew 2π/lead
//   regulated (md25.regulation 1, the boards' default): the byte is a speed —
//            β = 128 + round(ω_m / md25.speed_per_step)   (eq. 40: 0.16 rad/s a step)
//            and the loads play no part: the board's own regulator makes up for them
//   unregulated (0): the byte is the H-bridge's duty, so it carries the voltage of eq. 37,
//            V = R_a·τ_m/K_s + K_s·ω_m with τ_m = τ/K_r, as β = 128 + round(128·V/V_rated);
//            K_s = V_rated/ω_no-load and R_a = V_rated/I_stall from the EMG30's data
// MD25 mode 0 is offset binary (128 = stop), clamped to 0..255.
//
// A step is coarse: 0.16 rad/s, 8 mm/s at a wheel's rim. In a closed loop the feedback makes
// up for each byte's rounding; an open-loop stream of bytes (a dry run replayed) has none, and
// a slow motion rounded would stay up to half a step off for as long as it lasts (the thesis'
// experiment drives its platform 10 cm at 1.9 steps at most: 4.3 % too far). Rounding::carried
// carries what each byte rounds off into the motor's next one (error diffusion), so that the
// bytes' mean over a few periods is the speed asked for — only between moving bytes, never
// into a stop: a board's regulator starts again from rest at each stop, and a motor whose byte
// flickers to 128 at every other period does not start at all (the plant's model, measured:
// the platform then went 11 % short). Below one step a carried byte rounds as a plain one.
//
// A motor whose bytes ask it to turn while its encoder counts nothing is silent: stalled (its
// shaft jammed: the current climbs to the stall's) or its encoder dead (the current stays low,
// and a regulating board, which measures the speed from it, drives the motor harder). The
// counts the bytes asked for since its count last moved, signed (a byte flickering ±1 about a
// stop asks for nothing), tell it from a slow motor: a working one shows a count for each. The
// bytes' speed is taken as the board applies it, ramped by md25.acceleration steps every 25 ms
// (its register 14), with the boards regulating (md25.regulation 1; unregulated, the byte is a
// duty that carries the loads too, and no silence is judged). After a reading late by more than three periods (a stalled link, during
// which the bridge's watchdog may have stopped the motors) the silences start again.
//
// Reading: each wheel rolls 2π·r/N per count, the revolute joint turns 2π/(N·worm_ratio), each
// leadscrew travels lead/N (N = motor.encoder_counts). The boards' 32-bit counters wrap: the
// counts since the reset are summed from differences modulo 2³².
#pragma once

#include <array>
#include <cstdint>

#include "mmprint/core/config.hpp"
#include "mmprint/core/joint_space.hpp"
#include "mmprint/drivers/device.hpp"

namespace mmprint::drivers {

// The bridge's motors, in the order of its bytes and counters (and of the trajectory CSV's
// beta_left … beta_r columns).
enum Motor : int { kLeftWheel = 0, kRightWheel, kRotMotor, kZMotor, kRMotor };

class Md25Interface {
 public:
  enum class Rounding {
    nearest,  // each byte to its nearest step (a closed loop)
    carried,  // each byte's rounding carried into the next (an open-loop stream)
  };
  explicit Md25Interface(const Config& config, Rounding rounding = Rounding::nearest);

  // What the boards are asked for when the host connects (md25.*).
  BoardSettings settings() const { return settings_; }
  bool regulated() const { return settings_.regulation; }

  // The five bytes for one period's command (each carrying the previous byte's rounding); the
  // extruder's steps are left at 0. Counts the bytes clamped to 0..255 (clamped()).
  MotorCommand command(const JointCommand& command);
  int clamped() const { return clamped_; }  // in the last command

  // [rad/s] each motor's output-shaft speed for η (eq. 38).
  std::array<double, kMotors> motor_speeds(const QuasiVelocity& eta) const;

  // The readings count from this telemetry on; the commands carry no rounding from before.
  void reset(const Telemetry& telemetry);
  JointReading reading(const Telemetry& telemetry);

  struct Silence {
    int motor = -1;
    double asked = 0;    // [counts] the bytes asked for since its count last moved (signed)
    double seconds = 0;  // [s] since then
    double current = 0;  // [A] its current now
  };
  Silence silence(int motor) const;  // Motor

 private:
  static std::uint8_t byte_of_steps(double steps, bool* clamped);
  std::array<double, kMotors> joint_rates(const QuasiVelocity& eta) const;  // per motor

  BoardSettings settings_;
  bool carry_;
  double half_track_;                             // [m]
  std::array<double, kMotors> reduction_{};       // K_r: motor speed per joint rate (eq. 38)
  std::array<double, kMotors> steps_per_rate_{};  // byte steps per unit of joint rate
  std::array<double, kMotors> steps_per_load_{};  // per N·m or N (unregulated only)
  std::array<double, kMotors> per_count_{};       // [m, m, rad, m, m] joint travel a count
  std::array<std::int32_t, kMotors> last_{};
  std::array<std::int64_t, kMotors> counts_{};  // since the reset
  std::array<double, kMotors> residual_{};      // [steps] the last bytes' rounding
  double counts_per_step_;                      // [counts/s] a byte's step asks for
  std::array<int, kMotors> steps_{};            // the last bytes, from 128
  double ramp_;                                 // [steps/s] the boards' acceleration
  double stale_;  // [s] a reading later than this after the last one: the link stalled
  std::array<double, kMotors> applied_{};          // [steps] as the boards ramp to steps_
  std::array<double, kMotors> asked_{}, quiet_{};  // since each count last moved
  std::array<double, kMotors> currents_{};
  double last_time_ = 0;
  int clamped_ = 0;
};

}  // namespace mmprint::drivers
