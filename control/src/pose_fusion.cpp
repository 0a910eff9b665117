#include "mmprint/control/pose_fusion.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "mmprint/core/units.hpp"

namespace mmprint::control {

void PoseFusion::reset(double t, const Eigen::Vector3d& pose, const Eigen::Matrix3d& cov) {
  ekf_.reset(pose, cov);
  t_ = t;
  history_.clear();
  streak_ = false;
}

void PoseFusion::predict(double t, double left, double right) {
  history_.push_back({t_, t, left, right, ekf_.pose(), ekf_.covariance()});
  ekf_.predict(left, right, t - t_);
  t_ = t;
  while (!history_.empty() && history_.front().t1 < t - horizon_) history_.pop_front();
}

PoseFusion::Outcome PoseFusion::correct(double t, const Eigen::Vector3d& z,
                                        const Eigen::Matrix3d& r, double gate) {
  if (t > t_ + 1e-9) {
    ++counts_.too_new;
    return Outcome::too_new;
  }
  // The first step that ends after t: the measurement falls inside it (or before the first
  // one kept).
  const auto it = std::upper_bound(history_.begin(), history_.end(), t,
                                   [](double v, const Step& s) { return v < s.t1; });
  const bool now = it == history_.end();  // t is the last reading's instant: no replay
  if ((now && t < t_ - 1e-9) || (!now && t < it->t0 - 1e-9)) {
    // Before the first step kept, or — with no history since a reset — before the reset,
    // where the estimate was another one.
    ++counts_.too_old;
    return Outcome::too_old;
  }
  const Eigen::Vector3d pose_now = ekf_.pose();
  const Eigen::Matrix3d cov_now = ekf_.covariance();
  const double a = now ? 1.0 : rewind_into(it, t);
  const Eigen::Vector3d estimate = ekf_.pose();  // at t
  if (ekf_.update(z, r, gate)) {
    streak_ = false;
    if (!now) replay_from(it, t, a);
    ++counts_.applied;
    return Outcome::applied;
  }
  ++counts_.gated;
  if (!refused(t, z, r, estimate, gate)) {
    ekf_.reset(pose_now, cov_now);
    return Outcome::gated;
  }
  // The cameras have agreed with each other, and not with the estimate, for longer than
  // relocalise_after: the estimate at t becomes their pose.
  ekf_.reset(z, r);
  if (!now) replay_from(it, t, a);
  streak_ = false;
  ++counts_.relocalised;
  counts_.relocalised_at = t;
  counts_.relocalised_by = z - estimate;
  counts_.relocalised_by.z() = units::wrap_angle(counts_.relocalised_by.z());
  return Outcome::relocalised;
}

double PoseFusion::rewind_into(std::deque<Step>::iterator it, double t) {
  // Back to the state before that step, then the part of it before t.
  const double span = it->t1 - it->t0;
  const double a = span > 0 ? std::clamp((t - it->t0) / span, 0.0, 1.0) : 1.0;
  ekf_.reset(it->pose, it->covariance);
  ekf_.predict(a * it->left, a * it->right, a * span);
  return a;
}

void PoseFusion::replay_from(std::deque<Step>::iterator it, double t, double a) {
  // The step splits at t: its second part starts from the changed state (a later
  // measurement inside it keeps this one). Then the rest of it and every step since are
  // replayed, each keeping the state before it.
  const auto at = static_cast<std::size_t>(it - history_.begin());
  Step second{t, it->t1, (1 - a) * it->left, (1 - a) * it->right, ekf_.pose(), ekf_.covariance()};
  it->t1 = t;
  it->left *= a;
  it->right *= a;
  history_.insert(history_.begin() + static_cast<std::ptrdiff_t>(at) + 1, second);
  ekf_.predict(second.left, second.right, second.t1 - second.t0);
  for (std::size_t i = at + 2; i < history_.size(); ++i) {
    Step& s = history_[i];
    s.pose = ekf_.pose();
    s.covariance = ekf_.covariance();
    ekf_.predict(s.left, s.right, s.t1 - s.t0);
  }
}

bool PoseFusion::refused(double t, const Eigen::Vector3d& z, const Eigen::Matrix3d& r,
                         const Eigen::Vector3d& estimate, double gate) {
  Eigen::Vector3d nu = z - estimate;
  nu[2] = units::wrap_angle(nu[2]);
  bool agrees = false;
  if (streak_) {
    Eigen::Vector3d d = nu - innovation_;
    d[2] = units::wrap_angle(d[2]);
    const Eigen::Matrix3d s = r + innovation_cov_;
    agrees = d.dot(s.inverse() * d) <= gate;  // false for a NaN
    if (!agrees) ++counts_.inconsistent;
  }
  if (agrees) {
    refused_last_ = std::max(refused_last_, t);
  } else {
    streak_ = true;
    refused_since_ = refused_last_ = t;
  }
  innovation_ = nu;
  innovation_cov_ = r;
  counts_.longest_refused = std::max(counts_.longest_refused, refused_last_ - refused_since_);
  return refused_last_ - refused_since_ >= relocalise_after_;
}

}  // namespace mmprint::control
