// The platform's pose from the wheels and the cameras: the odometry EKF (odometry_ekf.hpp)
// corrected by the vision poses at the instants their frames were exposed.
//
// A frame arrives vision.latency after its exposure, while the odometry has already moved the
// estimate on. The filter keeps the last `horizon` seconds of odometry steps with the state
// before each; a pose measured at t goes in at t — the step around t split in proportion —
// and the steps since are replayed on the corrected state (the standard "out-of-sequence
// measurement by reprocessing": exact for the EKF, at the cost of the replay). A measurement
// older than the horizon, or one the Mahalanobis gate rejects, changes nothing — unless the
// gate keeps rejecting poses that agree with each other: then the odometry is what is wrong
// (a slip, a bump, a start far from where it was told), and the filter re-localises.
//
// Re-localisation, as robot_localization's and AMCL's recoveries: each refused pose leaves its
// innovation (the pose minus the estimate at its instant). While consecutive refused poses
// agree on that innovation (their difference passes the gate against the two poses' own
// covariances: they see one and the same offset), a streak runs; when it has run
// `relocalise_after` seconds, the estimate at the last pose's instant is replaced by that pose
// (with its covariance) and the steps since are replayed. A streak breaks on an applied pose
// or on a refused one that disagrees: cameras that keep disagreeing among themselves are never
// believed, and are counted as such (Counts::inconsistent).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>

#include "mmprint/control/odometry_ekf.hpp"

namespace mmprint::control {

class PoseFusion {
 public:
  enum class Outcome { applied, gated, too_old, too_new, relocalised };

  PoseFusion(double track_width, double wheel_noise, double count = 0, double horizon = 2.0,
             Eigen::Vector2d drift = Eigen::Vector2d::Zero(), double relocalise_after = 1.0)
      : ekf_(track_width, wheel_noise, count, drift),
        horizon_(horizon),
        relocalise_after_(relocalise_after) {}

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
    std::uint64_t relocalised = 0;   // times the cameras' pose replaced the estimate
    std::uint64_t inconsistent = 0;  // refused poses that disagreed with the one before
    double longest_refused = 0;      // [s] the longest run of refused poses
    // The last re-localisation: when (the pose's time) and by how much the estimate moved.
    double relocalised_at = 0;  // [s]
    Eigen::Vector3d relocalised_by = Eigen::Vector3d::Zero();  // [m, m, rad] camera − estimate
  };
  const Counts& counts() const { return counts_; }
  // [s] how long the poses have been refused without a break (0 while they are applied).
  double refused_for() const { return streak_ ? refused_last_ - refused_since_ : 0.0; }

 private:
  struct Step {
    double t0, t1;  // [s] the reading before and this one
    double left, right;
    Eigen::Vector3d pose;  // the state before the step
    Eigen::Matrix3d covariance;
  };
  // The state at measurement time t from the step `it` (which ends after t): leaves the
  // filter there and returns the fraction of the step before t.
  double rewind_into(std::deque<Step>::iterator it, double t);
  // After the state at t was changed: splits the step at t and replays every step since.
  void replay_from(std::deque<Step>::iterator it, double t, double a);
  // A refused pose: its innovation extends the streak or starts one; true when the streak has
  // run long enough to re-localise on it.
  bool refused(double t, const Eigen::Vector3d& z, const Eigen::Matrix3d& r,
               const Eigen::Vector3d& estimate, double gate);

  OdometryEkf ekf_;
  double horizon_;
  double relocalise_after_;
  double t_ = 0;
  std::deque<Step> history_;
  Counts counts_;
  // the streak of refused poses that agree
  bool streak_ = false;
  double refused_since_ = 0, refused_last_ = 0;  // [s]
  Eigen::Vector3d innovation_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d innovation_cov_ = Eigen::Matrix3d::Zero();
};

}  // namespace mmprint::control
