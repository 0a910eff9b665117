#include "mmprint/planner/joint_trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mmprint::planner {

namespace {

using Q = Eigen::Matrix<double, 6, 1>;

// The cubic law's progress s(τ) = 3τ² − 2τ³ in [0, 1].
double cubic(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * (3 - 2 * tau);
}

// q after a fraction s of piece p from q0: the platform on its arc, the arm joints linear in s.
Q advance(const Q& q0, const JointPiece& p, double s) {
  Q q = q0;
  const double th0 = q0[2], sigma = p.forward * s, dth = p.turn * s;
  if (std::abs(p.turn) < 1e-12 || std::abs(p.forward) < 1e-15) {
    q[0] += sigma * std::cos(th0);
    q[1] += sigma * std::sin(th0);
  } else {  // constant curvature κ = turn / forward
    const double k = p.turn / p.forward;
    q[0] += (std::sin(th0 + dth) - std::sin(th0)) / k;
    q[1] -= (std::cos(th0 + dth) - std::cos(th0)) / k;
  }
  q[2] += dth;
  q[3] += p.rot * s;
  q[4] += p.z * s;
  q[5] += p.r * s;
  return q;
}

}  // namespace

JointTrajectory::JointTrajectory(const Q& start, std::vector<JointPiece> pieces, double rate_hz)
    : pieces_(std::move(pieces)), rate_(rate_hz) {
  Q q = start;
  for (const JointPiece& p : pieces_) {
    starts_.push_back(q);
    t0_.push_back(duration_);
    q = advance(q, p, 1.0);
    duration_ += p.duration;
  }
  starts_.push_back(q);
}

std::vector<JointLimitViolation> JointTrajectory::check(const JointLimits& L) const {
  std::vector<JointLimitViolation> out;
  struct Axis {
    const char* name;
    double JointPiece::*delta;
    double vmax, amax;
    const double* stroke;  // nullptr: none
    int index;             // in q (for the strokes)
    const char* unit;
  };
  const Axis axes[] = {
      {"forward (v)", &JointPiece::forward, L.velocity.v, L.acceleration.v, nullptr, 0, "m"},
      {"turn (omega)", &JointPiece::turn, L.velocity.omega, L.acceleration.omega, nullptr, 2, "rad"},
      {"rot_q", &JointPiece::rot, L.velocity.rot_dot, L.acceleration.rot_dot, L.rot_q, 3, "rad"},
      {"z_q", &JointPiece::z, L.velocity.z_dot, L.acceleration.z_dot, L.z_q, 4, "m"},
      {"r_q", &JointPiece::r, L.velocity.r_dot, L.acceleration.r_dot, L.r_q, 5, "m"},
  };
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const JointPiece& p = pieces_[i];
    for (const Axis& a : axes) {
      const double d = std::abs(p.*a.delta), T = p.duration;
      if (d == 0) continue;
      const double v = 1.5 * d / T, acc = 6 * d / (T * T);
      if (v > a.vmax * (1 + 1e-12))
        out.push_back({i, fmt::format("{} peaks at {:.4g} {}/s, above its limit {:.4g} {}/s: make "
                                      "the piece last at least {:.3g} s",
                                      a.name, v, a.unit, a.vmax, a.unit, 1.5 * d / a.vmax)});
      if (acc > a.amax * (1 + 1e-12))
        out.push_back({i, fmt::format("{} accelerates at {:.4g} {}/s², above its limit {:.4g} "
                                      "{}/s²: make the piece last at least {:.3g} s",
                                      a.name, acc, a.unit, a.amax, a.unit,
                                      std::sqrt(6 * d / a.amax))});
      if (a.stroke) {
        const double end = starts_[i + 1][a.index];  // the cubic law is monotone: ends suffice
        if (end < a.stroke[0] - 1e-12 || end > a.stroke[1] + 1e-12)
          out.push_back({i, fmt::format("{} ends at {:.4g} {}, outside its stroke [{:.4g}, {:.4g}]",
                                        a.name, end, a.unit, a.stroke[0], a.stroke[1])});
      }
    }
  }
  return out;
}

Q JointTrajectory::at(double t, std::uint64_t* line) const {
  if (pieces_.empty()) {
    if (line) *line = 0;
    return starts_.front();
  }
  t = std::clamp(t, 0.0, duration_);
  auto it = std::upper_bound(t0_.begin(), t0_.end(), t);
  const std::size_t i = it == t0_.begin() ? 0 : static_cast<std::size_t>(it - t0_.begin()) - 1;
  const JointPiece& p = pieces_[i];
  if (line) *line = p.line;
  return advance(starts_[i], p, cubic((t - t0_[i]) / p.duration));
}

bool JointTrajectory::next(JointSample& out) {
  if (done_) return false;
  const double T = 1 / rate_;
  const double t = static_cast<double>(tick_) * T;
  out.t = t;
  out.q = at(t, &out.line);
  const Q q1 = at(t + T);
  // η over the period: the platform's chord length along the mean heading (the exact arc for
  // constant v and ω, as kinematics' integrate()), the arm joints' secants.
  const double dth = q1[2] - out.q[2];
  const double half = 0.5 * dth;
  const double sinc = std::abs(half) < 1e-4 ? 1 - half * half / 6 : std::sin(half) / half;
  const double chord = std::hypot(q1[0] - out.q[0], q1[1] - out.q[1]);
  const double dir = (q1[0] - out.q[0]) * std::cos(out.q[2] + half) +
                     (q1[1] - out.q[1]) * std::sin(out.q[2] + half);
  out.eta[0] = (dir < 0 ? -chord : chord) / sinc / T;
  out.eta[1] = dth / T;
  for (int k = 0; k < 3; ++k) out.eta[2 + k] = (q1[3 + k] - out.q[3 + k]) / T;
  if (t >= duration_) {
    out.eta.setZero();
    done_ = true;
  }
  ++tick_;
  return true;
}

}  // namespace mmprint::planner
