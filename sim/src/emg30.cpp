#include "mmprint/sim/emg30.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmprint::sim {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
}

Emg30Params Emg30Params::from(const MotorConfig& m, const SimMotorConfig& s) {
  Emg30Params p;
  p.resistance = m.voltage / m.stall_current;
  p.inductance = s.inductance;
  p.k = (m.voltage - p.resistance * s.no_load_current) / m.no_load_speed;
  p.inertia = s.inertia;
  const double friction = p.k * s.no_load_current;  // at the no-load speed
  p.coulomb = s.coulomb_share * friction;
  p.viscous = (1 - s.coulomb_share) * friction / m.no_load_speed;
  p.counts_per_rev = m.encoder_counts;
  return p;
}

void Emg30::step(double dt, double volts, double load) {
  if (!(dt > 0)) return;
  // Sub-steps of at most a quarter of L/R (and 0.1 ms): the current is integrated
  // implicitly, so any step is stable; short ones keep it accurate.
  const double tau_e = p_.inductance / p_.resistance;
  const double h_max = std::min(1e-4, 0.25 * tau_e);
  const int n = std::max(1, static_cast<int>(std::ceil(dt / h_max)));
  const double h = dt / n;
  for (int k = 0; k < n; ++k) substep(h, volts, load);
}

void Emg30::substep(double h, double volts, double load) {
  // Armature: implicit in i (unconditionally stable), with ω of the sub-step's start.
  i_ = (i_ + h / p_.inductance * (volts - p_.k * w_)) / (1 + h * p_.resistance / p_.inductance);
  const double drive = p_.k * i_ - load;  // torque before friction
  if (jammed_) {  // the shaft held whatever the torque: the current climbs to V/R
    w_ = 0;
    return;
  }
  if (w_ == 0 && std::abs(drive) <= p_.coulomb) return;  // static friction holds it
  // Rotor: viscous friction implicit; Coulomb friction opposes the motion, and cannot reverse
  // it within a sub-step (it stops the shaft instead).
  const double dir = w_ != 0 ? (w_ > 0 ? 1.0 : -1.0) : (drive > 0 ? 1.0 : -1.0);
  double w = (w_ + h / p_.inertia * (drive - p_.coulomb * dir)) / (1 + h * p_.viscous / p_.inertia);
  if (w_ != 0 && w * w_ < 0) w = 0;  // friction brought it to rest
  theta_ += 0.5 * (w_ + w) * h;
  w_ = w;
}

std::int64_t Emg30::counts() const {
  if (dead_) return frozen_;
  return static_cast<std::int64_t>(std::floor(theta_ * p_.counts_per_rev / kTwoPi));
}

void Emg30::set_faults(bool jammed, bool encoder_dead) {
  jammed_ = jammed;
  if (encoder_dead && !dead_) frozen_ = counts();
  dead_ = encoder_dead;
}

}  // namespace mmprint::sim
