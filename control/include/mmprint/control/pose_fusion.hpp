// The platform's pose from the wheels and the cameras: the odometry EKF (odometry_ekf.hpp)
// corrected by the vision poses at the instants their frames were exposed.
//
// A frame arrives vision.latency after its exposure, while the odometry has already moved the
// estimate on. The filter keeps the last `horizon` seconds of odometry steps with the state
// before each; a pose measured at t goes in at t — the step around t split in proportion —
// and the steps since are replayed on the corrected state (the standard "out-of-sequence
// measurement by reprocessing": exact for the EKF, at the cost of the replay). A measurement
// older than the horizon, or one the Mahalanobis gate rejects, changes nothing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>

#include "mmprint/control/odometry_ekf.hpp"

namespace mmprint::control {

class PoseFusion {
 public:
  enum class Outcome { applied, gated, too_old, too_new };

  PoseFusion(double track_width, double wheel_noise, double count = 0, double horizon = 2.0,
             Eigen::Vector2d drift = Eigen::Vector2d::Zero())
      : ekf_(track_width, wheel_noise, count, drift), horizon_(horizon) {}

  void reset(double t, const Eigen::Vector3d& pose,
             const Eigen::Matrix3d& covariance = Eigen::Matrix3d::Zero());
  // The wheels rolled (left, right) [m] from the last reading to this one, at time t [s].
  void predict(double t, double left, double right);
  // A pose measured at time t (not after the last reading), with its covariance.
  Outcome correct(double t, const Eigen::Vector3d& pose, const Eigen::Matrix3d& covariance,
                  double gate = OdometryEkf::kGate999);

  const Eigen::Vector3d& pose() const { return ekf_.pose(); }
  const Eigen::Matrix3d& covariance() const { return ekf_.covariance(); }
  double time() const { return t_; }
  double last_mahalanobis2() const { return ekf_.last_mahalanobis2(); }

  struct Counts {
    std::uint64_t applied = 0, gated = 0, too_old = 0, too_new = 0;
  };
  const Counts& counts() const { return counts_; }

 private:
  struct Step {
    double t0, t1;  // [s] the reading before and this one
    double left, right;
    Eigen::Vector3d pose;  // the state before the step
    Eigen::Matrix3d covariance;
  };
  OdometryEkf ekf_;
  double horizon_;
  double t_ = 0;
  std::deque<Step> history_;
  Counts counts_;
};

}  // namespace mmprint::control
