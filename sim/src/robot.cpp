#include "mmprint/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmprint::sim {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kG = 9.81;

// Joint units per motor radian: the revolute joint's, then each leadscrew's.
std::array<double, 3> drive_ratios(const Config& c) {
  return {1 / c.drive.worm_ratio, c.drive.lead_z / kTwoPi, c.drive.lead_r / kTwoPi};
}

// The three boards, each motor with its load's inertia and friction reflected into it.
std::array<Md25, Robot::kBoards> make_boards(const Config& c) {
  const SimConfig& s = c.sim;
  const Emg30Params base = Emg30Params::from(c.motor, s.motor);
  const double r = c.platform.wheel_radius, b = c.platform.track_width;
  // The wheels: the platform's inertia and rolling resistance.
  Emg30Params wheel = base;
  wheel.inertia += r * r * (s.platform.mass / 4 + s.platform.inertia / (b * b));
  wheel.coulomb += r * s.platform.rolling_resistance * s.platform.mass * kG / 2;
  // The arm: through the joints' transmissions.
  const auto [k_rot, k_z, k_r] = drive_ratios(c);
  const ArmDynamics& d = c.dynamics;
  const double reach = c.platform.initial_arm[2] - d.r_com;
  Emg30Params rot = base, z = base, rr = base;
  rot.inertia += k_rot * k_rot * (d.rot_inertia + d.r_inertia + d.r_mass * reach * reach);
  z.inertia += k_z * k_z * (d.z_mass + d.r_mass);
  rr.inertia += k_r * k_r * d.r_mass;
  if (s.ideal == 0) {
    rot.coulomb += k_rot * s.joints.friction[0];
    z.coulomb += k_z * s.joints.friction[1];
    rr.coulomb += k_r * s.joints.friction[2];
  }
  // The boards' speed step: the nominal one with their error (a flaw of the boards, kept by
  // sim.ideal as the motors' are).
  const double step = c.md25.speed_per_step * (1 + s.md25.speed_per_step_error);
  return {Md25(wheel, wheel, c.motor, s.md25, step), Md25(rot, base, c.motor, s.md25, step),
          Md25(z, rr, c.motor, s.md25, step)};
}

}  // namespace

Robot::Robot(const Config& config)
    : c_(config),
      faults_(config.sim),
      geometry_(TrueGeometry::of(config)),
      boards_(make_boards(config)),
      rng_(static_cast<std::uint64_t>(config.sim.seed)) {
  const SimConfig& s = c_.sim;
  const bool ideal = s.ideal != 0;
  const double r = c_.platform.wheel_radius, b = c_.platform.track_width;
  for (int i = 0; i < 2; ++i)
    wheel_radius_[i] = r * (1 + (ideal ? 0.0 : s.platform.wheel_radius_error[i]));
  track_ = b * (1 + (ideal ? 0.0 : s.platform.track_width_error));
  const std::array<double, 3> ks = drive_ratios(c_);
  gravity_torque_ = ks[1] * (c_.dynamics.z_mass + c_.dynamics.r_mass) * kG;

  q_ << c_.platform.initial_pose[0], c_.platform.initial_pose[1], c_.platform.initial_pose[2],
      c_.platform.initial_arm[0], c_.platform.initial_arm[1], c_.platform.initial_arm[2];
  // The drives start engaged on the upper side of their gaps: joint = k·φ + offset.
  const int where[3][2] = {{1, 0}, {2, 0}, {2, 1}};
  for (int j = 0; j < 3; ++j) {
    Drive& dr = drives_[static_cast<std::size_t>(j)];
    dr.board = where[j][0];
    dr.motor = where[j][1];
    dr.k = ks[j];
    dr.backlash = ideal ? 0.0 : s.joints.backlash[j];
    dr.offset = q_[3 + j];  // φ = 0 at the start
  }
}

Eigen::Vector3d Robot::nozzle() const { return geometry_.nozzle(q_); }

void Robot::advance(double dt) {
  while (dt > 1e-12) {
    const double h = std::min(dt, kStep);
    step(h);
    dt -= h;
  }
}

void Robot::step(double h) {
  const SimConfig& s = c_.sim;
  const bool ideal = s.ideal != 0;
  // sim.faults: each motor's jam and encoder as they are now.
  if (!faults_.empty()) {
    static constexpr int kAt[kFaultMotors][2] = {{0, 0}, {0, 1}, {1, 0}, {2, 0}, {2, 1}};
    for (int m = 0; m < kFaultMotors; ++m)
      boards_[static_cast<std::size_t>(kAt[m][0])].set_faults(kAt[m][1], faults_.stalled(m, t_),
                                                              faults_.encoder_dead(m, t_));
  }
  // Motors: the vertical screw carries the arm's weight (positive z_q lifts it).
  std::array<double, 2> before{};
  for (int i = 0; i < 2; ++i) before[static_cast<std::size_t>(i)] = boards_[0].motor(i).angle();
  boards_[0].step(h, 0, 0);
  boards_[1].step(h, 0, 0);
  boards_[2].step(h, gravity_torque_, 0);

  // The arm's joints through their gaps.
  for (int j = 0; j < 3; ++j) {
    const Drive& dr = drives_[static_cast<std::size_t>(j)];
    const double pushed =
        dr.k * boards_[static_cast<std::size_t>(dr.board)].motor(dr.motor).angle() + dr.offset;
    double& joint = q_[3 + j];
    // The joint sits anywhere in [pushed − gap, pushed]: pushed from below it follows the upper
    // contact, from above the lower one.
    if (joint > pushed) joint = pushed;
    if (joint < pushed - dr.backlash) joint = pushed - dr.backlash;
  }

  // The wheels on the floor.
  double v_wheel[2];
  for (std::size_t i = 0; i < 2; ++i) {
    if (!ideal && s.platform.slip > 0) {
      // Ornstein–Uhlenbeck: stationary standard deviation `slip`, correlation time slip_time.
      const double a = std::exp(-h / s.platform.slip_time);
      slip_[i] = a * slip_[i] + s.platform.slip * std::sqrt(1 - a * a) * normal_(rng_);
    }
    const double rim =
        (boards_[0].motor(static_cast<int>(i)).angle() - before[i]) * wheel_radius_[i];
    v_wheel[i] = rim * (1 - slip_[i]);  // displacement over h
    if (!faults_.empty()) v_wheel[i] *= 1 - faults_.slip(static_cast<int>(i), t_);
  }
  const double ds = 0.5 * (v_wheel[0] + v_wheel[1]);
  double dtheta = (v_wheel[1] - v_wheel[0]) / track_;
  if (!ideal && s.platform.floor_noise > 0)
    dtheta += s.platform.floor_noise * std::sqrt(std::abs(ds)) * normal_(rng_);
  // The unicycle's exact arc for this step.
  const double half = 0.5 * dtheta;
  const double chord = std::abs(half) < 1e-9 ? ds : ds * std::sin(half) / half;
  q_[0] += chord * std::cos(q_[2] + half);
  q_[1] += chord * std::sin(q_[2] + half);
  q_[2] += dtheta;
  if (!faults_.empty()) q_.head<3>() += faults_.bumps(t_, t_ + h);
  t_ += h;
}

}  // namespace mmprint::sim
