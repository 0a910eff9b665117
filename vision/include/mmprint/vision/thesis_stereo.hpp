// The thesis' scheme (section 2.5.2 and 3.2), for comparison: one pair of targets, the pose
// from eq. 18–26, and three independent Kalman filters on θ_q, x_q and y_q.
//
// With the two targets' rectified depths Z1, Z2 (eq. 18) and their mapped spacing Δx, the
// rig's angle to the targets' wall is asin(ΔZ/Δx) (eq. 19); the first target's lateral offset
// X1 = (x1 − cx)·Z1/f (eq. 20) gives its distance h = √(X1² + Z1²) (eq. 21) and bearing
// γ = atan(X1/Z1) (eq. 22) from the left camera; the camera is then h back from the target
// along the bearing θ_q + ψ − γ (eq. 23–25, ψ the optical axis' yaw on the platform), and the
// platform's centre the camera's offset back from there (eq. 26, the offset the rig's own).
// Eq. 19 needs the pair's order: target 1 is the one the left camera sees further left.
//
// The filters (section 3.2: "the filtered values based on the previously obtained unfiltered
// ones"): each variable a random walk, x_k = x_{k−1} + w (variance q per frame), measured with
// variance r; no odometry between frames.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "mmprint/vision/stereo_pose.hpp"

namespace mmprint::vision {

// Eq. 18–26 on two sightings (the map says where their targets are); none if they do not
// give an angle (|ΔZ| > Δx).
std::optional<Eigen::Vector3d> thesis_pose(const StereoLocaliser& localiser, const Sighting& a,
                                           const Sighting& b);

class ScalarKalman {
 public:
  ScalarKalman(double q, double r) : q_(q), r_(r) {}
  double update(double z);  // the filtered value after the measurement z
  double value() const { return x_; }

 private:
  double q_, r_, x_ = 0, p_ = -1;  // p < 0: not started
};

// The three filters of the thesis on its eq. 19–26 pose.
class ThesisFilters {
 public:
  // Per-frame random-walk variances (q) and measurement variances (r) of x, y [m²], θ [rad²].
  ThesisFilters(const Eigen::Vector3d& q, const Eigen::Vector3d& r)
      : x_(q[0], r[0]), y_(q[1], r[1]), theta_(q[2], r[2]) {}
  Eigen::Vector3d update(const Eigen::Vector3d& measured) {
    return {x_.update(measured[0]), y_.update(measured[1]), theta_.update(measured[2])};
  }

 private:
  ScalarKalman x_, y_, theta_;
};

}  // namespace mmprint::vision
