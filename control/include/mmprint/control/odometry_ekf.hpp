// The platform's pose from its wheels, in an extended Kalman filter on the unicycle model,
// ready to take an absolute pose (the cameras of the vision issue) with Mahalanobis gating.
//
// Predict, for the wheels' travel (l, r) since the last call (from encoder counts and the
// nominal wheel radius), with s = (l + r)/2, Δθ = (r − l)/b, θ_m = θ + Δθ/2:
//   x' = x + s·cos θ_m,   y' = y + s·sin θ_m,   θ' = θ + Δθ
//   P' = F·P·Fᵀ + G·Q·Gᵀ,   Q = diag(k·|l| + c(l), k·|r| + c(r))   (k:
//   control.odometry.wheel_noise)
// with c(d) = u²/12·min(1, |d|/u) the counts' resolution u (a travel read from counts is off by
// up to one count: the heading between two wheels moves in steps of u/b).
// F = ∂(x', y', θ')/∂(x, y, θ) and G = ∂(x', y', θ')/∂(l, r) in closed form (tested against
// finite differences). The variance thus grows with the distance each wheel rolls, as slip
// and radius errors do (Borenstein's odometry error model) — and, by D·Δt (D:
// control.odometry.drift_noise), with the time: a platform standing still is not known
// better and better forever (a nudge, a bias of the cameras). Without it the covariance of a
// standing platform stays where it was, and a camera whose pose sits a little outside the
// gate is refused for as long as the platform stands: measured on the bundled cube printed
// in place, 41 688 of 41 891 poses refused after the first 15 s.
//
// Update with a measured pose z (covariance R): innovation ν = z − x (heading wrapped),
// S = P + R; rejected when νᵀ·S⁻¹·ν exceeds the gate (default: χ² of 3 degrees of freedom at
// 99.9 %, 16.27); else K = P·S⁻¹, x += K·ν, P = (I − K)·P·(I − K)ᵀ + K·R·Kᵀ (Joseph form,
// symmetric and positive whatever the rounding).
#pragma once

#include <Eigen/Core>

#include "mmprint/core/config.hpp"

namespace mmprint::control {

class OdometryEkf {
 public:
  static constexpr double kGate999 = 16.266;  // χ²(3 dof) at 99.9 %

  // `count`: the rim travel of one encoder count [m] (0: counts of no size); `drift`: the
  // variance the pose gains a second [m²/s, rad²/s] (x and y share the first).
  OdometryEkf(double track_width, double wheel_noise, double count = 0,
              Eigen::Vector2d drift = Eigen::Vector2d::Zero())
      : b_(track_width), k_(wheel_noise), u_(count), u2_12_(count * count / 12), drift_(drift) {}
  static OdometryEkf from_config(const Config& config);

  void reset(const Eigen::Vector3d& pose,
             const Eigen::Matrix3d& covariance = Eigen::Matrix3d::Zero());
  // [m] each wheel's travel since the last call, `dt` [s] later.
  void predict(double left, double right, double dt = 0);
  // Returns false (and changes nothing) when the measurement fails the gate.
  bool update(const Eigen::Vector3d& measured, const Eigen::Matrix3d& noise,
              double gate = kGate999);

  const Eigen::Vector3d& pose() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return p_; }
  double last_mahalanobis2() const { return d2_; }

  // The motion model and its Jacobians (public for the tests).
  static Eigen::Vector3d motion(const Eigen::Vector3d& pose, double left, double right, double b);
  static void jacobians(const Eigen::Vector3d& pose, double left, double right, double b,
                        Eigen::Matrix3d& f, Eigen::Matrix<double, 3, 2>& g);

 private:
  double b_, k_, u_, u2_12_;
  Eigen::Vector2d drift_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
  double d2_ = 0;
};

}  // namespace mmprint::control
