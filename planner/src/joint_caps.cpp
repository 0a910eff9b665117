#include "mmprint/planner/joint_caps.hpp"

#include <numbers>
#include <Eigen/LU>
#include <cmath>

#include "mmprint/kinematics/robot_model.hpp"

namespace mmprint::planner {

std::string_view to_string(CapSource s) {
  switch (s) {
    case CapSource::none: return "none";
    case CapSource::rot_dot: return "rot_dot";
    case CapSource::z_dot: return "z_dot";
    case CapSource::r_dot: return "r_dot";
  }
  return "?";
}

namespace {

struct Gains {
  double rot = 0, z = 0, r = 0;  // largest |arm rate| per unit nozzle speed
};

// The arm rates J_arm⁻¹·u for unit nozzle directions u, their largest magnitudes over the
// configurations: the revolute joint across its stroke, the reach at both ends of its stroke
// (the rates are monotone in r_q), the platform's heading at 0 (the arm's rates do not depend
// on it: rotating the platform rotates the whole picture).
Gains arm_gains(const Config& c, bool vertical) {
  const kinematics::RobotModel model(c.geometry);
  Gains g;
  constexpr int kRot = 24, kDir = 24;
  constexpr double kPi = std::numbers::pi;
  for (const double r : {c.limits.r_q[0], c.limits.r_q[1]}) {
    for (int i = 0; i <= kRot; ++i) {
      kinematics::Q q = kinematics::Q::Zero();
      q[kinematics::kRotQ] = c.limits.rot_q[0] + (c.limits.rot_q[1] - c.limits.rot_q[0]) * i / kRot;
      q[kinematics::kRq] = r;
      const kinematics::JacobianQv jqv = model.jacobian_qv(q);
      const Eigen::Matrix3d arm = jqv.block<3, 3>(0, kinematics::kRotDot);
      const Eigen::Matrix3d inv = arm.inverse();
      for (int k = 0; k < (vertical ? 1 : kDir); ++k) {
        const double a = 2 * kPi * k / kDir;
        const Eigen::Vector3d u =
            vertical ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(std::cos(a), std::sin(a), 0);
        const Eigen::Vector3d rates = inv * u;
        g.rot = std::max(g.rot, std::abs(rates[0]));
        g.z = std::max(g.z, std::abs(rates[1]));
        g.r = std::max(g.r, std::abs(rates[2]));
      }
    }
  }
  return g;
}

// min over the joints of limit_i / gain_i, and which joint it was.
void cap(const Gains& g, double rot, double z, double r, double margin, double& out,
         CapSource& source) {
  out = 1e300;
  source = CapSource::none;
  const auto consider = [&](double gain, double limit, CapSource s) {
    if (gain > 1e-12 && margin * limit / gain < out) {
      out = margin * limit / gain;
      source = s;
    }
  };
  consider(g.rot, rot, CapSource::rot_dot);
  consider(g.z, z, CapSource::z_dot);
  consider(g.r, r, CapSource::r_dot);
}

}  // namespace

JointCaps JointCaps::from_config(const Config& c, double margin) {
  const QuasiLimits& v = c.limits.velocity;
  const QuasiLimits& a = c.limits.acceleration;
  const double T = 1.0 / c.control.rate_hz;
  JointCaps caps;
  for (const bool vertical : {false, true}) {
    const Gains g = arm_gains(c, vertical);
    double& vel = vertical ? caps.v_z : caps.v_xy;
    double& acc = vertical ? caps.a_z : caps.a_xy;
    double& jump = vertical ? caps.jump_z : caps.jump_xy;
    CapSource& vs = vertical ? caps.v_z_source : caps.v_xy_source;
    CapSource& as = vertical ? caps.a_z_source : caps.a_xy_source;
    CapSource& js = vertical ? caps.jump_z_source : caps.jump_xy_source;
    cap(g, v.rot_dot, v.z_dot, v.r_dot, margin, vel, vs);
    cap(g, a.rot_dot, a.z_dot, a.r_dot, margin, acc, as);
    cap(g, a.rot_dot * T, a.z_dot * T, a.r_dot * T, margin, jump, js);
  }
  return caps;
}

}  // namespace mmprint::planner
