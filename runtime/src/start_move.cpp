#include "mmprint/runtime/start_move.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mmprint/control/arm_loads.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/kinematics/robot_model.hpp"

namespace mmprint::runtime {

namespace {

using kinematics::Q;

double angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

bool StartMove::needed(const Q& from, const Q& start) {
  const Q d = start - from;
  return std::hypot(d[0], d[1]) > 1e-3 || std::abs(angle(d[2])) > 1e-3 ||
         std::abs(d[3]) > 1e-3 || std::abs(d[4]) > 1e-3 || std::abs(d[5]) > 1e-3;
}

StartMove::StartMove(Plan& plan, const Q& from, const Config& c, const std::string& name)
    : plan_(plan), from_(from) {
  const Q to = plan.start();
  const double drive = std::hypot(to[0] - from[0], to[1] - from[1]);
  if (drive > c.print.max_start_drive)
    throw InputError(
        {name, 0, 0},
        fmt::format("the plan starts {:.3f} m from where the robot stands ({:.3f}, {:.3f} m, "
                    "heading {:.1f}°; the plan's start {:.3f}, {:.3f} m), more than "
                    "print.max_start_drive ({:.3f} m): place the robot there, or set "
                    "platform.initial_pose to where it stands",
                    drive, from[0], from[1], from[2] * 180 / std::numbers::pi, to[0], to[1],
                    c.print.max_start_drive));
  // The waypoints: lifted, faced, driven, turned, arm set, lowered.
  const double z_up = std::min(c.limits.z_q[1], std::max(from[4], to[4]) + c.print.pause_lift);
  std::vector<Q> way{from};
  const auto to_way = [&](Q q) {
    if (StartMove::needed(way.back(), q)) way.push_back(q);
  };
  Q q = from;
  q[4] = z_up;
  to_way(q);
  if (drive > 1e-3) {
    q[2] = std::atan2(to[1] - from[1], to[0] - from[0]);
    to_way(q);
    q[0] = to[0];
    q[1] = to[1];
    to_way(q);
  }
  q[2] = to[2];
  to_way(q);
  q[3] = to[3];
  q[5] = to[5];
  to_way(q);
  q[4] = to[4];
  to_way(q);

  // Each segment at half its joints' speed limits on s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (its peak
  // rate 15/8 of the mean).
  const double T = 1 / c.control.rate_hz;
  const kinematics::RobotModel model(c.geometry);
  const double gentle[5] = {0.5 * c.limits.velocity.v, 0.5 * c.limits.velocity.omega,
                            0.5 * c.limits.velocity.rot_dot, 0.5 * c.limits.velocity.z_dot,
                            0.5 * c.limits.velocity.r_dot};
  QuasiVelocity before = QuasiVelocity::Zero();
  double t = 0;
  for (std::size_t k = 0; k + 1 < way.size(); ++k) {
    const Q& a = way[k];
    const Q& b = way[k + 1];
    const double dd = std::hypot(b[0] - a[0], b[1] - a[1]), dth = angle(b[2] - a[2]);
    const double span[5] = {dd, std::abs(dth), std::abs(b[3] - a[3]), std::abs(b[4] - a[4]),
                            std::abs(b[5] - a[5])};
    double seconds = 0;
    for (int j = 0; j < 5; ++j) seconds = std::max(seconds, 15.0 / 8.0 * span[j] / gentle[j]);
    const auto n = static_cast<int>(std::ceil(seconds / T));
    const double heading = dd > 0 ? std::atan2(b[1] - a[1], b[0] - a[0]) : a[2];
    for (int i = 0; i < n; ++i) {
      const double tau = static_cast<double>(i) / n, dur = n * T;
      const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      const double sd = 30 * tau * tau * (1 - tau) * (1 - tau) / dur;
      PlanPoint p;
      p.staging = true;
      p.t = t;
      p.q = a;
      p.q[0] += s * (b[0] - a[0]);
      p.q[1] += s * (b[1] - a[1]);
      p.q[2] = a[2] + s * dth;
      for (int j = 3; j < 6; ++j) p.q[j] += s * (b[j] - a[j]);
      p.nozzle = p.nozzle_fk = model.nozzle(p.q);
      QuasiVelocity eta;
      eta << sd * dd * std::cos(heading - a[2]), sd * dth, sd * (b[3] - a[3]), sd * (b[4] - a[4]),
          sd * (b[5] - a[5]);
      const Eigen::Vector3d rates = eta.tail<3>();
      p.command = {eta, control::arm_loads(c.dynamics, p.q.tail<3>(), rates,
                                           (rates - before.tail<3>()) / T)};
      before = eta;
      move_.push_back(p);
      t += T;
    }
  }
  duration_ = t;
}

bool StartMove::next(PlanPoint& p) {
  if (next_ < move_.size()) {
    p = move_[next_++];
    return true;
  }
  p.staging = false;  // the plans fill in only their own fields
  if (!plan_.next(p)) return false;
  p.t += duration_;
  return true;
}

}  // namespace mmprint::runtime
