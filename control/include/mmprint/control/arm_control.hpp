// The arm joints' control laws: Merabet & Gu's nonlinear model-based predictive control
// (thesis section 2.6.1, eq. 28–32) on the arm's Newton–Euler model, and a plain feed-forward
// + PI baseline to compare against.
//
// NMPC. The joints Y = [rot_q, z_q, r_q] obey B(q)·q'' + C(q, q')·q' + g(q) = τ (eq. 27; here
// B, C·q' and g in the closed form of control/arm_loads.hpp, which the tests
// check against the recursive Newton–Euler). Over the prediction time τ the error is expanded
// to second order, e(t + s) = e + s·ė + s²/2·ë (eq. 29–30), with ë set by the control (held
// over the horizon); minimising κ = ½∫₀^τ e(t + s)² ds (eq. 28) over ë gives
//   ∫₀^τ (e + s·ė + s²/2·ë)·s²/2 ds = 0  ⇒  ë = −K1·e − K2·ė,   K1 = 10/(3τ²),  K2 = 5/(2τ),
// the gains of the law (eq. 31):
//   u = B0(q)·(ÿ_d − K1·e − K2·ė) + C(q, q')·q' + g(q) − δ_est
// and the uncertainty estimate (eq. 32), an integral action in disguise:
//   δ_est = L·(ė + K2·e + K1·∫e),   L = B0(q)·λ   (λ: control.arm.observer_rate)
// With a disturbance d in the joints' accelerations, s = ė + K2·e + K1·∫e obeys ṡ = d − λ·s:
// s settles at d/λ and the error itself at zero.
//
// PI baseline: rates q'_cmd = q'_d + kp·e + ki·∫e with e = Y_d − Y, no model.
#pragma once

#include <Eigen/Core>

#include "mmprint/core/config.hpp"

namespace mmprint::control {

struct ArmState {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();   // [rad, m, m] rot_q, z_q, r_q
  Eigen::Vector3d qd = Eigen::Vector3d::Zero();  // their rates
};

struct ArmReference {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector3d qd = Eigen::Vector3d::Zero();
  Eigen::Vector3d qdd = Eigen::Vector3d::Zero();
};

// B(q) (diagonal for this arm), C(q, q')·q' + g(q), from arm_loads.
struct ArmModel {
  Eigen::Vector3d mass;  // the diagonal of B
  Eigen::Vector3d bias;  // C·q' + g
  static ArmModel at(const ArmDynamics& dynamics, const ArmState& state);
};

class ArmNmpc {
 public:
  ArmNmpc(const ArmDynamics& dynamics, double prediction_time, double observer_rate, double period);
  static ArmNmpc from_config(const Config& config);

  // The joint torques/forces [N·m, N, N] for this period; accumulates ∫e.
  Eigen::Vector3d torques(const ArmState& state, const ArmReference& reference);
  void reset() { integral_.setZero(); }
  // Anti-windup: takes back the last call's integration for the joints in `mask` (their
  // command was clamped).
  void unwind(const Eigen::Array3d& mask) { integral_ -= (mask * last_.array()).matrix(); }

  double k1() const { return k1_; }
  double k2() const { return k2_; }

 private:
  ArmDynamics m_;
  double k1_, k2_, rate_, period_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();  // the last call's T·e
};

class ArmPi {
 public:
  ArmPi(double kp, double ki, double period) : kp_(kp), ki_(ki), period_(period) {}
  static ArmPi from_config(const Config& config);

  Eigen::Vector3d rates(const ArmState& state, const ArmReference& reference);  // q'_cmd
  void reset() { integral_.setZero(); }
  void unwind(const Eigen::Array3d& mask) { integral_ -= (mask * last_.array()).matrix(); }

 private:
  double kp_, ki_, period_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero(), last_ = Eigen::Vector3d::Zero();
};

}  // namespace mmprint::control
