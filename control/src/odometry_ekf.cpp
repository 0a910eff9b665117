#include "mmprint/control/odometry_ekf.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmprint::control {

OdometryEkf OdometryEkf::from_config(const Config& c) {
  const OdometryConfig& o = c.control.odometry;
  OdometryEkf f(c.platform.track_width, o.wheel_noise, 0,
                Eigen::Vector2d(o.drift_noise[0], o.drift_noise[1]));
  f.reset(c.platform.initial_pose);
  return f;
}

void OdometryEkf::reset(const Eigen::Vector3d& pose, const Eigen::Matrix3d& covariance) {
  x_ = pose;
  p_ = covariance;
}

Eigen::Vector3d OdometryEkf::motion(const Eigen::Vector3d& x, double l, double r, double b) {
  const double s = 0.5 * (l + r), dth = (r - l) / b, m = x[2] + 0.5 * dth;
  return {x[0] + s * std::cos(m), x[1] + s * std::sin(m), x[2] + dth};
}

void OdometryEkf::jacobians(const Eigen::Vector3d& x, double l, double r, double b,
                            Eigen::Matrix3d& f, Eigen::Matrix<double, 3, 2>& g) {
  const double s = 0.5 * (l + r), m = x[2] + 0.5 * (r - l) / b;
  const double c = std::cos(m), sn = std::sin(m);
  f << 1, 0, -s * sn,  //
      0, 1, s * c,     //
      0, 0, 1;
  // θ_m moves by ∓1/(2b) per metre of the left/right wheel.
  g << 0.5 * c + s * sn / (2 * b), 0.5 * c - s * sn / (2 * b),  //
      0.5 * sn - s * c / (2 * b), 0.5 * sn + s * c / (2 * b),   //
      -1 / b, 1 / b;
}

void OdometryEkf::predict(double l, double r, double dt) {
  Eigen::Matrix3d f;
  Eigen::Matrix<double, 3, 2> g;
  jacobians(x_, l, r, b_, f, g);
  // The counts' own resolution: a travel read from counts is off by up to a count either way,
  // variance u²/12 a reading when the wheel turns a count or more, in proportion below.
  const auto quantum = [this](double d) { return u2_12_ * std::min(1.0, std::abs(d) / u_); };
  const Eigen::Vector2d q(k_ * std::abs(l) + (u_ > 0 ? quantum(l) : 0.0),
                          k_ * std::abs(r) + (u_ > 0 ? quantum(r) : 0.0));
  x_ = motion(x_, l, r, b_);
  p_ = f * p_ * f.transpose() + g * q.asDiagonal() * g.transpose();
  if (dt > 0) p_.diagonal() += dt * Eigen::Vector3d(drift_[0], drift_[0], drift_[1]);
}

bool OdometryEkf::update(const Eigen::Vector3d& z, const Eigen::Matrix3d& noise, double gate) {
  Eigen::Vector3d nu = z - x_;
  nu[2] = std::remainder(nu[2], 2 * std::numbers::pi);
  const Eigen::Matrix3d s = p_ + noise;
  const Eigen::Matrix3d s_inv = s.inverse();
  d2_ = nu.dot(s_inv * nu);
  if (!(d2_ <= gate)) return false;  // also a NaN
  const Eigen::Matrix3d k = p_ * s_inv;
  x_ += k * nu;
  const Eigen::Matrix3d i_k = Eigen::Matrix3d::Identity() - k;
  p_ = i_k * p_ * i_k.transpose() + k * noise * k.transpose();
  return true;
}

}  // namespace mmprint::control
