#include "mmprint/planner/time_law.hpp"

#include <algorithm>
#include <cmath>

namespace mmprint::planner {

namespace {

// A speed change from va to vb in time T with a triangular acceleration (peak at T/2), at
// time tau in [0, T]: both halves are cubics, the second the mirror image of the first.
PathState s_curve(double va, double vb, double T, double tau) {
  if (T <= 0) return {0, vb, 0};
  const double dv = vb - va, half = 0.5 * T;
  const double jerk = 4 * dv / (T * T);
  if (tau <= half) {
    return {va * tau + jerk * tau * tau * tau / 6, va + 0.5 * jerk * tau * tau, jerk * tau};
  }
  const double u = T - tau;  // time left
  const double dist = 0.5 * (va + vb) * T;
  return {dist - (vb * u - jerk * u * u * u / 6), vb - 0.5 * jerk * u * u, jerk * u};
}

}  // namespace

TimeLaw::TimeLaw(double length, double v_entry, double v_exit, double v_max, double a_mean)
    : length_(length), a_mean_(a_mean) {
  v0_ = std::clamp(v_entry, 0.0, v_max);
  v1_ = std::clamp(v_exit, 0.0, v_max);
  // Reachability (the lookahead's promise, kept to rounding): lower whichever end is too fast.
  const double reach = 2 * a_mean * length;
  if (v1_ * v1_ > v0_ * v0_ + reach) v1_ = std::sqrt(v0_ * v0_ + reach);
  if (v0_ * v0_ > v1_ * v1_ + reach) v0_ = std::sqrt(v1_ * v1_ + reach);
  // The highest speed from which both ends are met within the length:
  //   (v_p² − v0²)/(2a) + (v_p² − v1²)/(2a) ≤ L.
  const double vp2 = a_mean * length + 0.5 * (v0_ * v0_ + v1_ * v1_);
  v_peak_ = std::max({std::min(v_max, std::sqrt(vp2)), v0_, v1_});
  t_acc_ = (v_peak_ - v0_) / a_mean;
  t_dec_ = (v_peak_ - v1_) / a_mean;
  s_acc_ = 0.5 * (v0_ + v_peak_) * t_acc_;
  const double s_dec = 0.5 * (v_peak_ + v1_) * t_dec_;
  const double cruise = std::max(0.0, length - s_acc_ - s_dec);
  t_cruise_ = v_peak_ > 0 ? cruise / v_peak_ : 0.0;
  s_cruise_ = s_acc_ + cruise;
}

PathState TimeLaw::at(double t) const {
  if (t <= 0) return {0, v0_, 0};
  if (t < t_acc_) return s_curve(v0_, v_peak_, t_acc_, t);
  t -= t_acc_;
  if (t < t_cruise_) return {s_acc_ + v_peak_ * t, v_peak_, 0};
  t -= t_cruise_;
  if (t < t_dec_) {
    PathState p = s_curve(v_peak_, v1_, t_dec_, t);
    p.s = std::min(length_, s_cruise_ + p.s);
    return p;
  }
  return {length_, v1_, 0};
}

}  // namespace mmprint::planner
