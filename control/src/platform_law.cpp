#include "mmprint/control/platform_law.hpp"

#include <cmath>
#include <numbers>

namespace mmprint::control {

PlatformTracking PlatformTracking::from_config(const Config& c) {
  PlatformLawConfig k = c.control.platform;
  if (k.gain_speed == 0) k.gain_speed = derived_gain_speed(c);
  return PlatformTracking(k.law == 0 ? Law::thesis : Law::kanayama, k);
}

double PlatformTracking::derived_gain_speed(const Config& c) {
  return c.limits.acceleration.rot_dot / (c.limits.velocity.rot_dot * c.control.platform.k3);
}

PlatformErrors PlatformTracking::errors(const Eigen::Vector3d& pose, const Eigen::Vector3d& ref) {
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  const double dx = ref[0] - pose[0], dy = ref[1] - pose[1];
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(ref[2] - pose[2], 2 * std::numbers::pi)};
}

PlatformCommand PlatformTracking::command(const Eigen::Vector3d& pose,
                                          const PlatformReference& ref) const {
  const PlatformErrors e = errors(pose, ref.pose);
  PlatformCommand u;
  u.v = ref.v * std::cos(e.theta) + k_.k1 * e.d;
  if (law_ == Law::thesis) {  // eq. 35 and 36 as published
    u.v += k_.k4 * (e.d < 0 ? -1.0 : 1.0) * e.l * e.l;
    u.omega = ref.omega + ref.v * (k_.k2 * e.l + k_.k3 * std::sin(e.theta));
    return u;
  }
  // Kanayama's law, driving either way: the heading term takes |v_d| (with v_d it would push
  // the heading the wrong way in reverse), and k5 turns a standing platform.
  // Above gain_speed the gains scale (k2·s², k3·s with s = gain_speed/|v_d|): the lateral
  // error's natural frequency and damping rate stay those at gain_speed, and the law is still
  // Kanayama's with the scaled gains (its Lyapunov function takes k2·s²). gain_speed 0: none.
  const double speed = std::abs(ref.v);
  const double s = speed > k_.gain_speed && k_.gain_speed > 0 ? k_.gain_speed / speed : 1.0;
  u.omega = ref.omega + ref.v * k_.k2 * s * s * e.l + (speed * k_.k3 * s + k_.k5) * std::sin(e.theta);
  return u;
}

}  // namespace mmprint::control
