// Distribution across platform and arm in the ideal kinematic loop (perfect actuators, the
// control rate of the configuration): paths far larger than the arm's stroke, and a small
// zig-zag infill, each with cubic time laws. At every sample: the nozzle within 0.05 mm of its
// plan, every joint inside its stroke, velocity and acceleration limits, the platform never
// sideways (eq. 6), and no wheel-speed spike at the corners.
#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mmprint/kinematics/platform_guide.hpp"

using namespace mmprint;
using namespace mmprint::kinematics;

namespace {

constexpr double kPi = std::numbers::pi;

struct Sample {
  Eigen::Vector3d p, v;  // [m], [m/s]
};

// Nozzle acceleration the test paths keep to, as the planner will: the cubic law's peak
// acceleration is 6·L/T² (at both ends of a segment), its peak speed 1.5·L/T.
constexpr double kAccel = 0.05;  // [m/s²]

// Straight segments, each on a cubic time law s(τ) = L(3τ² − 2τ³) of peak speed `speed` at
// most, and longer where the segment is too short for it (the 0.45 mm steps of an infill).
std::vector<Sample> polyline(const std::vector<Eigen::Vector3d>& pts, double speed, double rate) {
  std::vector<Sample> out;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const Eigen::Vector3d d = pts[k + 1] - pts[k];
    const double L = d.norm(), T = std::max(1.5 * L / speed, std::sqrt(6 * L / kAccel));
    const auto n = static_cast<int>(std::ceil(T * rate));
    for (int i = 0; i < n; ++i) {
      const double tau = i / (T * rate);
      const double s = 3 * tau * tau - 2 * tau * tau * tau, sd = (6 * tau - 6 * tau * tau) / T;
      out.push_back({pts[k] + s * d, sd * d});
    }
  }
  out.push_back({pts.back(), Eigen::Vector3d::Zero()});
  return out;
}

// A full circle on one cubic time law of its arc length.
std::vector<Sample> circle(const Eigen::Vector3d& start, double radius, double speed, double rate) {
  std::vector<Sample> out;
  const Eigen::Vector3d centre = start + Eigen::Vector3d(0, radius, 0);
  const double L = 2 * kPi * radius, T = 1.5 * L / speed;
  const auto n = static_cast<int>(std::ceil(T * rate));
  for (int i = 0; i <= n; ++i) {
    const double tau = std::min(1.0, i / (T * rate));
    const double s = L * (3 * tau * tau - 2 * tau * tau * tau);
    const double sd = L * (6 * tau - 6 * tau * tau) / T;
    const double a = s / radius - kPi / 2;
    out.push_back({centre + radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0),
                   sd * Eigen::Vector3d(-std::sin(a), std::cos(a), 0)});
  }
  return out;
}

struct Figures {
  double max_error = 0;        // [m]
  double max_sideways = 0;     // [m/s]
  double max_omega_accel = 0;  // [rad/s²]
  double max_wheel_accel = 0;  // [m/s²]
  double platform_travel = 0;  // [m]
  double min_r = 1e9, max_r = -1e9, min_rot = 1e9, max_rot = -1e9;
  int degraded = 0, failed = 0, samples = 0;
  bool limits_ok = true;
};

Figures run(const std::vector<Sample>& path, const char* name) {
  const Config c = default_config();
  const RobotModel model(c.geometry);
  const IkOptions o = IkOptions::from_config(c);
  const DlsIk ik(model, o);
  PlatformGuide guide(model, o, GuideOptions::from_config(c));
  Q q = Q::Zero();
  q[kRotQ] = o.rot_preferred;
  q[kRq] = o.r_preferred;
  q[kZq] = 0.05;
  // Put the path where the nozzle starts.
  const Eigen::Vector3d shift = model.nozzle(q) - path.front().p;
  guide.reset(q);
  Eta eta = Eta::Zero();
  Figures f;
  const JointLimits& L = o.limits;
  const double vmax[5] = {L.velocity.v, L.velocity.omega, L.velocity.rot_dot, L.velocity.z_dot,
                          L.velocity.r_dot};
  const double amax[5] = {L.acceleration.v, L.acceleration.omega, L.acceleration.rot_dot,
                          L.acceleration.z_dot, L.acceleration.r_dot};
  const double half_track = c.platform.track_width / 2;
  for (const Sample& s : path) {
    IkInput in;
    in.q = q;
    in.eta_previous = eta;
    in.x_desired << s.p + shift, 0;
    in.xdot_desired << s.v, 0;
    guide.update(q, in.x_desired, in);
    IkResult r;
    ik.step(in, r);
    ++f.samples;
    f.max_error = std::max(f.max_error, r.error);
    f.degraded += r.status == IkStatus::degraded;
    f.failed += r.status == IkStatus::failed;
    for (int i = 0; i < 5; ++i) {
      if (std::abs(r.eta[i]) > vmax[i] * (1 + 1e-9)) f.limits_ok = false;
      if (std::abs(r.eta[i] - eta[i]) > amax[i] * o.period * (1 + 1e-9) + 1e-15)
        f.limits_ok = false;
    }
    f.max_omega_accel =
        std::max(f.max_omega_accel, std::abs(r.eta[kOmega] - eta[kOmega]) / o.period);
    for (const double side : {-1.0, 1.0}) {
      const double w1 = r.eta[kV] + side * half_track * r.eta[kOmega];
      const double w0 = eta[kV] + side * half_track * eta[kOmega];
      f.max_wheel_accel = std::max(f.max_wheel_accel, std::abs(w1 - w0) / o.period);
    }
    const Q next = ik.integrate(q, r.eta);
    // eq. 6 on the integrated motion: no sideways displacement of the wheel-axis centre.
    const double dx = next[kXq] - q[kXq], dy = next[kYq] - q[kYq];
    const double mid = 0.5 * (q[kThetaQ] + next[kThetaQ]);
    f.max_sideways =
        std::max(f.max_sideways, std::abs(-dx * std::sin(mid) + dy * std::cos(mid)) / o.period);
    f.platform_travel += std::hypot(dx, dy);
    for (int k = 0; k < 3; ++k) {
      const double* st = k == 0 ? L.rot_q : k == 1 ? L.z_q : L.r_q;
      if (next[kRotQ + k] < st[0] - 1e-12 || next[kRotQ + k] > st[1] + 1e-12) f.limits_ok = false;
    }
    f.min_r = std::min(f.min_r, next[kRq]);
    f.max_r = std::max(f.max_r, next[kRq]);
    f.min_rot = std::min(f.min_rot, next[kRotQ]);
    f.max_rot = std::max(f.max_rot, next[kRotQ]);
    eta = r.eta;
    q = next;
  }
  std::printf(
      "%-22s %6d samples: nozzle error max %.4f mm; r_q %.3f..%.3f m, rot_q %.3f..%.3f rad; "
      "platform %.3f m travelled, sideways max %.2g m/s; |dω/dt| max %.2f rad/s², wheel "
      "acceleration max %.3f m/s²; %d degraded, %d failed\n",
      name, f.samples, f.max_error * 1e3, f.min_r, f.max_r, f.min_rot, f.max_rot, f.platform_travel,
      f.max_sideways, f.max_omega_accel, f.max_wheel_accel, f.degraded, f.failed);
  return f;
}

// `max_error` [m]: the nozzle's largest error this path may leave.
void expect_good(const Figures& f, double max_error) {
  const Config c = default_config();
  EXPECT_LE(f.max_error, max_error);
  EXPECT_TRUE(f.limits_ok);
  EXPECT_EQ(f.failed, 0);
  EXPECT_LT(f.max_sideways, 1e-9);
  EXPECT_LE(f.max_omega_accel, c.limits.acceleration.omega * (1 + 1e-9));
  EXPECT_LE(f.max_wheel_accel, c.limits.acceleration.v +
                                   c.platform.track_width / 2 * c.limits.acceleration.omega + 1e-9);
}

const double kRate = default_config().control.rate_hz;

}  // namespace

TEST(Distribution, OneMetreSquare) {
  const auto path = polyline({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}}, 0.02, kRate);
  const Figures f = run(path, "1.0 m square");
  expect_good(f, 0.24e-6);  // measured 0.19 µm
  EXPECT_GT(f.platform_travel, 2.0);  // the platform carried the arm around
}

TEST(Distribution, TwoMetreLine) {
  const Figures f = run(polyline({{0, 0, 0}, {2, 0, 0}}, 0.03, kRate), "2 m line");
  expect_good(f, 0.15e-6);  // measured 0.12 µm
  EXPECT_GT(f.platform_travel, 1.8);
}

TEST(Distribution, HalfMetreCircle) {
  const Figures f = run(circle({0, 0, 0}, 0.25, 0.02, kRate), "0.5 m circle");
  expect_good(f, 0.09e-6);  // measured 0.07 µm
}

TEST(Distribution, TwentyMillimetreZigZag) {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 44; ++k) {  // 0.45 mm line spacing over 20 mm
    const double y = 0.45e-3 * k;
    pts.push_back({k % 2 ? 0.02 : 0.0, y, 0});
    pts.push_back({k % 2 ? 0.0 : 0.02, y, 0});
  }
  const Figures f = run(polyline(pts, 0.02, kRate), "20 mm zig-zag infill");
  expect_good(f, 6.1e-6);  // measured 4.88 µm: the IK's lag at the short legs' corners
}
