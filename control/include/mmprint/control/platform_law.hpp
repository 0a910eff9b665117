// The platform's tracking law (thesis section 2.6.2): a reference pose moving with (v_d, ω_d)
// and the platform's pose give the errors in the platform's frame (eq. 33),
//
//   e_D = cos θ·(x_d − x) + sin θ·(y_d − y),  e_L = −sin θ·(x_d − x) + cos θ·(y_d − y),
//   e_θ = θ_d − θ  (wrapped into [−π, π]),
//
// and the commanded speeds (eq. 35):
//
//   v = v_d·cos e_θ + k1·e_D + k4·sign(e_D)·e_L²        ω = ω_d + v_d·(k2·e_L + k3·sin e_θ)
//
// with sign(0) = 1 (eq. 36). Without the k4 term this is Kanayama, Kimura, Miyazaki &
// Noguchi's law (ICRA 1990), stable for v_d > 0 with the Lyapunov function
// V = (e_D² + e_L²)/2 + (1 − cos e_θ)/k2; linearised about zero error at constant v_d the
// lateral error obeys ë_L + v_d·k3·ė_L + v_d²·k2·e_L = 0, critically damped at k3² = 4·k2.
// The k4 term is discontinuous where e_D changes sign, so mmprint's default is Kanayama's —
// with two changes (law 1): the heading term uses |v_d|, so that the law also holds driving
// backwards (linearised, ë_L + |v_d|·k3·ė_L + v_d²·k2·e_L = 0 either way), and a term
// k5·sin e_θ that does not vanish at v_d = 0 (V̇ gains −(k5/k2)·sin² e_θ ≤ 0).
#pragma once

#include <Eigen/Core>

#include "mmprint/core/config.hpp"

namespace mmprint::control {

struct PlatformReference {
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // [m, m, rad] x_d, y_d, θ_d
  double v = 0;                                    // [m/s] v_d
  double omega = 0;                                // [rad/s] ω_d
};

struct PlatformErrors {
  double d = 0, l = 0, theta = 0;  // [m, m, rad] e_D, e_L, e_θ
};

struct PlatformCommand {
  double v = 0, omega = 0;  // [m/s, rad/s]
};

class PlatformTracking {
 public:
  enum class Law { thesis = 0, kanayama = 1 };

  PlatformTracking(Law law, const PlatformLawConfig& gains) : law_(law), k_(gains) {}
  static PlatformTracking from_config(const Config& config);
  // [m/s] the speed at which the heading bandwidth |v|·k3 reaches the revolute joint's own,
  // its acceleration over its speed limit: a heading swing of any size at a higher frequency
  // needs more acceleration of the joint than it has for the speed it needs, so the joint lags
  // and the heading error reaches the nozzle. 1.5/(0.55·100) = 0.027 m/s by default.
  static double derived_gain_speed(const Config& config);

  static PlatformErrors errors(const Eigen::Vector3d& pose, const Eigen::Vector3d& reference);
  PlatformCommand command(const Eigen::Vector3d& pose, const PlatformReference& reference) const;
  Law law() const { return law_; }

 private:
  Law law_;
  PlatformLawConfig k_;
};

// Below one step of the speed byte. A regulated MD25 makes its motor turn at a whole number
// of steps, 0.16 rad/s each: 8 mm/s at a wheel's rim, a turn of 64 mrad/s with the wheels one
// step apart. A law that asks both wheels for less than half a step is rounded to a stop, so
// a slow reference is not followed until its error has grown to make half a step: 3.7° of
// heading at k5 = 0.5/s, 1.3 mm along the driving direction at k1 = 3/s — the thesis' 10°
// turn in 10 s asks 0.4 step at most and ended 2.4° short. Once the reference stands, where
// the law's wheel speeds would both round to a stop, SubStep gives the platform one step,
// turning in place while |e_θ| > settle_heading or else driving straight while
// |e_D| > settle_distance, and holds it until the error is a quarter of its threshold or has
// changed sign; the law's own command otherwise. Each time it settles, the thresholds double
// until the reference moves again, as a servo's in-position window: a step overshoots (the
// motor coasts past the last reading, and an odometry count moves the heading by 3.5 mrad),
// and with fixed thresholds an overshoot past the threshold on the other side hunts from one
// count to the next (tried on the thesis' experiment with odometry alone: the nozzle 1.5 mm
// RMS off after the turn, where it was 0.3). The steps are whole, as the boards make
// them, and the error is taken out in one motion, not while the reference still creeps: from
// rest a board's regulator winds its duty up against the motor's static friction and breaks
// away at up to twice the step's speed, so a platform given one step at a time starts and
// stops by jumps (tried on the thesis' turn: the nozzle 4.6 mm off at the first, 0.54 against
// 0.42 mm RMS over the experiment) — which is also why a sigma-delta of the fractions, a
// motor flickering between a stop and a step, does not serve.
class SubStep {
 public:
  // step [m/s]: a wheel's rim speed of one step of the byte (0: no rounding to stop: off).
  SubStep(double step, double track_width, const PlatformLawConfig& gains);
  static SubStep from_config(const Config& config);  // off unless the boards regulate

  // standing: the reference stands (v_d = ω_d = 0); a moving one is left to the law.
  PlatformCommand command(const PlatformCommand& law, const PlatformErrors& errors, bool standing);
  bool engaged() const { return mode_ != Mode::none; }

 private:
  enum class Mode { none, turn, drive };
  double step_, half_track_, heading_, distance_;
  Mode mode_ = Mode::none;
  double sign_ = 0;
  double widen_ = 1;  // the thresholds' factor: doubled at each settling while the reference stands
};

}  // namespace mmprint::control
