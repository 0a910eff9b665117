#include "mmprint/vision/thesis_stereo.hpp"

#include <numbers>
#include <cmath>

namespace mmprint::vision {

std::optional<Eigen::Vector3d> thesis_pose(const StereoLocaliser& loc, const Sighting& a,
                                           const Sighting& b) {
  const StereoRig& rig = loc.rig();
  const bool a_first = a.left_rect.x < b.left_rect.x;
  const Sighting& s1 = a_first ? a : b;
  const Sighting& s2 = a_first ? b : a;
  const double f = rig.focal(), fb = f * rig.baseline(), cx = rig.principal().x;
  const double z1 = fb / (s1.left_rect.x - s1.right_rect.x);  // eq. 18
  const double z2 = fb / (s2.left_rect.x - s2.right_rect.x);
  if (!(z1 > 0 && z2 > 0)) return std::nullopt;
  const Eigen::Vector3d& m1 = loc.target(s1.id);
  const Eigen::Vector3d& m2 = loc.target(s2.id);
  const double dx = (m2 - m1).head<2>().norm();  // the targets' spacing
  const double ratio = (z2 - z1) / dx;
  if (!(std::abs(ratio) <= 1)) return std::nullopt;
  // The rig's optical axis (rectified) on the platform: its yaw ψ.
  const Eigen::Vector3d axis = rig.rectified_axes().col(2);
  const double psi = std::atan2(axis.y(), axis.x());
  // Eq. 19: the axis stands square to the wall (at the heading opposite the targets' faces)
  // when ΔZ = 0, and turns away from the farther target.
  const double theta = loc.target_yaw(s1.id) + std::numbers::pi - psi - std::asin(ratio);
  const double x1 = (s1.left_rect.x - cx) * z1 / f;  // eq. 20
  const double h = std::hypot(x1, z1);               // eq. 21
  const double gamma = std::atan(x1 / z1);           // eq. 22
  const double phi = theta + psi - gamma;            // eq. 23, in the world
  const Eigen::Vector2d camera = m1.head<2>() - h * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  // Eq. 26: from the left camera to the platform's centre.
  const double c = std::cos(theta), s = std::sin(theta);
  const Eigen::Vector3d& o = rig.left().centre;
  const Eigen::Vector2d centre =
      camera - Eigen::Vector2d(c * o.x() - s * o.y(), s * o.x() + c * o.y());
  return Eigen::Vector3d(centre.x(), centre.y(), std::remainder(theta, 2 * std::numbers::pi));
}

double ScalarKalman::update(double z) {
  if (p_ < 0) {  // the first measurement starts the filter
    x_ = z;
    p_ = r_;
    return x_;
  }
  const double p = p_ + q_;
  const double k = p / (p + r_);
  x_ += k * (z - x_);
  p_ = (1 - k) * p;
  return x_;
}

}  // namespace mmprint::vision
