// Closed-loop inverse kinematics of the redundant, nonholonomic robot at the velocity level:
// the thesis' eq. 12 with everything it left out put back.
//
//   η = η_N + J_W^#(λ) · (ẋ_d + K_P·e − J·η_N)            (eq. 12 with the null-space term)
//
// - J = J_qv (eq. 9), the task x = nozzle position (3-D: the round nozzle's yaw is free) or
//   position + yaw (4-D), so q' = S(q)·η never moves the platform sideways (eq. 6).
// - J_W^#(λ) is the weighted damped least-squares inverse: platform motion costs more than arm
//   motion (the platform is the less precise actuator), and the damping grows only near a
//   singularity, from the smallest singular value σ of the weighted Jacobian
//   (Nakamura & Hanafusa 1986; Chiaverini, Siciliano & Egeland 1994, IEEE TCST 2(2)):
//       λ² = (1 − (σ/ε)²)·λ_max²  for σ < ε,   λ² = 0 otherwise.
// - K_P = k/T with k = K_P·T < 1: the discrete error e_{k+1} = (1 − K_P·T)·e_k shrinks without
//   overshoot at the control period T.
// - η_N, the secondary objectives: keep rot_q and r_q at a preferred posture, away from their
//   stroke ends (gradient of a quadratic cost, Liégeois 1977).
// - Hard limits — strokes, velocities and accelerations of every quasi-velocity — are enforced
//   by Saturation in the Null Space (Flacco, De Luca & Khatib, ICRA 2012): a variable that
//   would pass its bound is fixed at it and the task is redistributed over the others; if even
//   that cannot meet the task, the task velocity is scaled down (and reported).
//
// step() neither allocates nor throws; it says how it went: ok, degraded (damped near a
// singularity, a limit saturated, the task scaled) or failed.
#pragma once

#include <cstdint>
#include <optional>

#include "mmprint/core/config.hpp"
#include "mmprint/kinematics/robot_model.hpp"

namespace mmprint::kinematics {

enum class IkStatus : std::uint8_t { ok, degraded, failed };

struct IkOptions {
  bool with_yaw = false;          // task: position (3-D) or position + yaw (4-D)
  double period = 0.01;           // [s] control period T
  double kp_period = 0.5;         // [1] K_P·T, in (0, 1)
  double sigma_threshold = 0.02;  // [1] ε: damping starts below this smallest singular value
  double damping_max = 0.02;      // [1] λ_max
  // > 0: the thesis' constant damping k of eq. 12 at every step instead of the variable λ
  // (used to reproduce the thesis' method, not by default)
  double constant_damping = 0;
  // Cost weights of the quasi-velocities [v, ω, rot_q', z_q', r_q'] (larger = used less).
  Eta weights = (Eta() << 400.0, 400.0, 1.0, 1.0, 1.0).finished();
  double posture_gain = 0.5;   // [1/s] pull of rot_q, r_q towards the preferred posture
  double rot_preferred = 0.0;  // [rad]
  double r_preferred = 0.175;  // [m]
  JointLimits limits;          // strokes, velocity and acceleration limits

  static IkOptions from_config(const Config& config);  // period from control.rate_hz
};

struct IkInput {
  Q q;                // current generalised coordinates
  Eta eta_previous;   // η of the previous step (for the acceleration limits)
  Zeta x_desired;     // [x, y, z, yaw] (yaw ignored for the 3-D task)
  Zeta xdot_desired;  // its time derivative
  // The platform's preferred quasi-velocities [v, ω] for the secondary objective (a guide
  // such as PlatformGuide sets them; zero: the platform moves only as the task needs).
  double v_preferred = 0;      // [m/s]
  double omega_preferred = 0;  // [rad/s]
  // Heading::of(q), when the caller has it already (else the step computes it).
  std::optional<Heading> heading = std::nullopt;
};

struct IkResult {
  Eta eta = Eta::Zero();  // commanded quasi-velocities
  IkStatus status = IkStatus::ok;
  double sigma_min = 0;        // smallest singular value of the weighted task Jacobian (where it is
                               // above sigma_threshold, a lower bound of it)
  double damping = 0;          // λ used
  double task_scale = 1;       // SNS task scaling (1 = the whole task)
  std::uint8_t saturated = 0;  // bit i: η_i was fixed at a bound
  double error = 0;            // [m] position error |x_d − x(q)| before the step
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] x(q): the nozzle before the step
};

class DlsIk {
 public:
  DlsIk(const RobotModel& model, const IkOptions& options);

  // One control period. Never allocates, never throws.
  IkStatus step(const IkInput& in, IkResult& out) const noexcept;

  // q after one period of η: the platform on the exact arc of constant (v, ω), the arm joints
  // by η·T, each arm joint clamped into its stroke.
  Q integrate(const Q& q, const Eta& eta) const noexcept { return integrate(q, Heading::of(q), eta); }
  Q integrate(const Q& q, const Heading& h, const Eta& eta) const noexcept;  // h = Heading::of(q)

  const IkOptions& options() const { return o_; }

 private:
  template <int M>
  IkStatus solve(const IkInput& in, IkResult& out) const noexcept;
  template <int M>
  [[gnu::noinline]] IkStatus saturate(const Eigen::Matrix<double, M, 5>& J,
                                      const Eigen::Matrix<double, M, 1>& xdot, const Eta& lo,
                                      const Eta& hi, const Eta& posture, bool conflict,
                                      IkResult& out) const noexcept;

  const RobotModel& model_;
  IkOptions o_;
  double stop_distance_[3] = {0, 0, 0};  // [rad, m, m] rot_q, z_q, r_q
  Eta w_inv_sqrt_;                        // W^(−1/2): the weights' inverse square roots
};

}  // namespace mmprint::kinematics
