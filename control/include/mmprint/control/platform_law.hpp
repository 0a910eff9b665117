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

}  // namespace mmprint::control
