#include "mmprint/control/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace mmprint::control {

MotorModel::MotorModel(const Config& c)
    : dynamics_(c.dynamics),
      k_s_(c.motor.voltage / c.motor.no_load_speed),
      r_a_(c.motor.voltage / c.motor.stall_current),
      wheel_(1.0 / c.platform.wheel_radius),
      half_track_(0.5 * c.platform.track_width),
      k_rot_(c.drive.worm_ratio),
      k_z_(2 * 3.14159265358979323846 / c.drive.lead_z),
      k_r_(2 * 3.14159265358979323846 / c.drive.lead_r),
      steps_per_volt_(1.0 / (k_s_ * kBetaStep)) {
  // β steps per unit of joint rate and of joint load: eq. 38, 37 and 40 folded into two
  // factors per motor, so that a period's bytes take no division.
  const double reduction[kMotors] = {wheel_, wheel_, k_rot_, k_z_, k_r_};
  for (int i = 0; i < kMotors; ++i) {
    steps_per_rate_[i] = steps_per_volt_ * k_s_ * reduction[i];
    steps_per_load_[i] = i < kRotMotor ? 0.0 : steps_per_volt_ * r_a_ / (k_s_ * reduction[i]);
  }
}

MotorVector MotorModel::speeds(const Eigen::Matrix<double, 5, 1>& eta) const {
  return {wheel_ * (eta[0] - half_track_ * eta[1]), wheel_ * (eta[0] + half_track_ * eta[1]),
          k_rot_ * eta[2], k_z_ * eta[3], k_r_ * eta[4]};
}

MotorVector MotorModel::torques(const Eigen::Vector3d& loads) const {
  // Power is kept through an ideal reduction: τ_m·ω_m = τ·q', so τ_m = τ/K_r.
  return {0.0, 0.0, loads[0] / k_rot_, loads[1] / k_z_, loads[2] / k_r_};
}

std::uint8_t MotorModel::beta_of_steps(double x, bool* clamped) {
  // Rounded half away from zero (std::round) without the library call: |x| is far below 2^52
  // whenever the byte is in range, and out of range it is clamped anyway.
  const bool out = !(x > -128.5 && x < 127.5);  // NaN counts as out of range
  if (clamped) *clamped = out;
  if (out) return std::isnan(x) ? std::uint8_t{128} : (x < 0 ? std::uint8_t{0} : std::uint8_t{255});
  const auto steps = static_cast<int>(x + (x < 0 ? -0.5 : 0.5));
  return static_cast<std::uint8_t>(128 + steps);
}

std::uint8_t MotorModel::beta(double volts, bool* clamped) const {
  return beta_of_steps(volts * steps_per_volt_, clamped);  // (V/K_s)/0.16
}

std::array<std::uint8_t, kMotors> MotorModel::betas(const Eigen::Matrix<double, 5, 1>& eta,
                                                    const Eigen::Vector3d& arm,
                                                    int* clamped) const {
  // The joint rate each motor turns with: the wheels' (v ∓ ω·track/2), the arm's own.
  const double rate[kMotors] = {eta[0] - half_track_ * eta[1], eta[0] + half_track_ * eta[1],
                                eta[2], eta[3], eta[4]};
  const double load[kMotors] = {0.0, 0.0, arm[0], arm[1], arm[2]};
  std::array<std::uint8_t, kMotors> out{};
  for (int i = 0; i < kMotors; ++i) {
    bool c = false;
    out[i] = beta_of_steps(steps_per_rate_[i] * rate[i] + steps_per_load_[i] * load[i], &c);
    if (c && clamped) ++*clamped;
  }
  return out;
}

std::array<std::uint8_t, kMotors> MotorModel::betas_for_motion(
    const Eigen::Matrix<double, 6, 1>& q, const Eigen::Matrix<double, 5, 1>& eta,
    const Eigen::Matrix<double, 5, 1>& eta_previous, double period, int* clamped) const {
  const Eigen::Vector3d rates = eta.tail<3>();
  const Eigen::Vector3d accel = (rates - eta_previous.tail<3>()) * (1 / period);
  return betas(eta, arm_loads(dynamics_, q.tail<3>(), rates, accel), clamped);
}

Eigen::Vector3d arm_loads(const ArmDynamics& m, const Eigen::Vector3d& q,
                          const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd) {
  constexpr double g = 9.81;
  const double rho = q[2] - m.r_com;
  return {(m.rot_inertia + m.r_inertia + m.r_mass * rho * rho) * qdd[0] +
              2 * m.r_mass * rho * qd[2] * qd[0],
          (m.z_mass + m.r_mass) * (qdd[1] + g), m.r_mass * (qdd[2] - rho * qd[0] * qd[0])};
}

}  // namespace mmprint::control
