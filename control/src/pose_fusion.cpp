#include "mmprint/control/pose_fusion.hpp"

#include <algorithm>

namespace mmprint::control {

void PoseFusion::reset(double t, const Eigen::Vector3d& pose, const Eigen::Matrix3d& cov) {
  ekf_.reset(pose, cov);
  t_ = t;
  history_.clear();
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
  if (it == history_.end()) {
    // No step ends after t: t is the last reading's instant (no replay), or — with no
    // history since a reset — before it, where the estimate was another one.
    if (t < t_ - 1e-9) {
      ++counts_.too_old;
      return Outcome::too_old;
    }
    const bool ok = ekf_.update(z, r, gate);
    ++(ok ? counts_.applied : counts_.gated);
    return ok ? Outcome::applied : Outcome::gated;
  }
  if (t < it->t0 - 1e-9) {
    ++counts_.too_old;
    return Outcome::too_old;
  }
  // Back to the state before that step, the part of it before t, the measurement.
  const Eigen::Vector3d pose_now = ekf_.pose();
  const Eigen::Matrix3d cov_now = ekf_.covariance();
  const double span = it->t1 - it->t0;
  const double a = span > 0 ? std::clamp((t - it->t0) / span, 0.0, 1.0) : 1.0;
  ekf_.reset(it->pose, it->covariance);
  ekf_.predict(a * it->left, a * it->right, a * span);
  if (!ekf_.update(z, r, gate)) {
    ekf_.reset(pose_now, cov_now);
    ++counts_.gated;
    return Outcome::gated;
  }
  // The step splits at t: its second part starts from the corrected state (a later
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
  ++counts_.applied;
  return Outcome::applied;
}

}  // namespace mmprint::control
