// An EMG30 gear motor as a plant: armature circuit, rotor and gearbox, friction, encoder.
// Everything at the output shaft (after the 30:1 gearbox), SI units:
//
//   L·di/dt = V − R·i − K·ω                  armature (R = V_rated/I_stall)
//   J·dω/dt = K·i − τ_f(ω) − τ_load          rotor and gearbox, reflected to the output
//   τ_f(ω)  = τ_c·sign(ω) + b·ω              Coulomb and viscous friction; sticks at rest
//                                            while |K·i − τ_load| ≤ τ_c
//
// K and the friction come from the datasheet's no-load point, not from V/ω_no-load: at no
// load the motor draws i₀ (150 mA) at ω₀ (216 rpm), so K = (V − R·i₀)/ω₀ and the friction
// at ω₀ is K·i₀, split between Coulomb and viscous by `coulomb_share`. The host's motor
// model (control/motor_model.hpp, the thesis' eq. 37) takes K_s = V/ω₀ instead: the
// difference is one of the simulator's honest flaws.
//
// The encoder counts `counts_per_rev` edges per output revolution (360 on the EMG30):
// counts = ⌊θ·N/2π⌋, integers only.
#pragma once

#include <cstdint>

#include "mmprint/core/config.hpp"

namespace mmprint::sim {

struct Emg30Params {
  double resistance;      // [Ω] R
  double inductance;      // [H] L
  double k;               // [V·s/rad] = [N·m/A] K at the output shaft
  double inertia;         // [kg·m²] J at the output shaft
  double coulomb;         // [N·m] τ_c
  double viscous;         // [N·m·s/rad] b
  double counts_per_rev;  // [1/rev]

  // From the datasheet figures of the configuration and the simulator's assumptions.
  static Emg30Params from(const MotorConfig& motor, const SimMotorConfig& sim);
};

class Emg30 {
 public:
  explicit Emg30(const Emg30Params& p) : p_(p) {}

  // Advances by dt [s] with the terminal voltage V [V] and the load torque at the output
  // shaft [N·m], in sub-steps short against the electrical time constant L/R.
  void step(double dt, double volts, double load_torque);

  double current() const { return i_; }    // [A]
  double speed() const { return w_; }      // [rad/s] output shaft
  double angle() const { return theta_; }  // [rad] output shaft, since the start
  std::int64_t counts() const;             // encoder edges since the start
  const Emg30Params& params() const { return p_; }
  // sim.faults: a jammed shaft turns no more; a dead encoder's count stays where it was.
  void set_faults(bool jammed, bool encoder_dead);

 private:
  void substep(double h, double volts, double load);
  Emg30Params p_;
  double i_ = 0, w_ = 0, theta_ = 0;
  bool jammed_ = false, dead_ = false;
  std::int64_t frozen_ = 0;  // the dead encoder's count
};

}  // namespace mmprint::sim
