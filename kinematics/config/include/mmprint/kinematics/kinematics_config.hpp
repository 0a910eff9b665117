// The kinematics' sections of the configuration: the robot's geometry (thesis Table 1), its
// joints' strokes and limits, the arm's masses, and how the IK splits the motion (control.ik).
// The structs carry their defaults (the thesis robot); the tables their keys' units, ranges and
// sources.
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"

namespace mmprint {

// Thesis Table 1: where the arm stands on the platform and where the nozzle is on the arm.
struct Geometry {
  double hplat = 0.15;  // [m] height of the arm's base frame above the wheel-axis frame
  double dbase = 0.10;  // [m] distance from the wheel-axis centre to the arm's base
  double alpha = 0.0;   // [rad] angle of that offset (Table 1 rows 6 and 8)
  double ee = 0.15;     // [m] nozzle offset along the last frame's z, which points down
};

// η = [v, ω, rot_q', z_q', r_q'] (eq. 8 prints dots on v and θ: η holds velocities).
struct QuasiLimits {
  double v = 0.0;        // [m/s]
  double omega = 0.0;    // [rad/s]
  double rot_dot = 0.0;  // [rad/s]
  double z_dot = 0.0;    // [m/s]
  double r_dot = 0.0;    // [m/s]
};

struct JointLimits {
  double rot_q[2] = {-std::numbers::pi / 2, std::numbers::pi / 2};  // [rad] revolute stroke
  double z_q[2] = {0.0, 0.15};                                      // [m] vertical leadscrew
  double r_q[2] = {0.05, 0.30};                                     // [m] horizontal leadscrew
  QuasiLimits velocity{0.30, 1.5, 0.55, 0.020, 0.020};
  QuasiLimits acceleration{0.50, 3.0, 1.5, 0.10, 0.10};
};

// Masses and inertias of the arm's moving parts, for the dynamics (eq. 27).
struct ArmDynamics {
  double rot_mass = 0.60;     // [kg] what the revolute joint turns: column and carriages
  double rot_inertia = 2e-3;  // [kg·m²] of the column about the revolute axis
  double z_mass = 0.45;       // [kg] what the vertical leadscrew lifts (carriage, arm, head)
  double r_mass = 0.30;       // [kg] horizontal arm and print head
  double r_inertia = 1e-3;    // [kg·m²] of the horizontal arm about its centre of mass
  double r_com = 0.0;         // [m] centre of mass of the horizontal arm from the nozzle axis
};

// How the nozzle's motion is split between the platform and the arm (kinematics/dls_ik.hpp,
// kinematics/platform_guide.hpp).
struct IkConfig {
  int yaw_task = 0;               // [1] 0: position task (3-D), 1: position and yaw (4-D)
  double kp_period = 0.5;         // [1] K_P·T of the closed loop, in (0, 1)
  double sigma_threshold = 0.02;  // [1] damping starts below this smallest singular value
  double damping_max = 0.02;      // [1] the largest damping λ_max
  double weight_v = 400.0;        // [1] cost of platform speed against arm joint speeds
  double weight_omega = 400.0;    // [1] cost of platform turning
  double posture_gain = 0.5;      // [1/s] pull towards the preferred arm posture
  double rot_preferred = 0.0;     // [rad] preferred revolute joint angle
  double r_preferred = 0.175;     // [m] preferred horizontal reach
  double leash = 0.03;            // [m] nozzle excursion the arm alone takes before the
                                  //     platform follows
  double guide_omega = 1.5;       // [rad/s] natural frequency of the platform's reference
  double heading_omega = 1.0;     // [rad/s] natural frequency of its heading
  double max_turn_rate = 0.3;     // [rad/s] fastest turn of the reference heading
  double max_turn_accel = 0.5;    // [rad/s²] its largest angular acceleration
};

}  // namespace mmprint

namespace mmprint::kinematics {

// geometry: where the arm stands on the platform, where the nozzle is on the arm.
inline const std::vector<ConfigKey<Geometry>>& geometry_keys() {
  static const std::vector<ConfigKey<Geometry>> keys = {
      {.name = "hplat",
       .unit = "m",
       .min = 0.0,
       .max = 1.0,
       .source =
           "height of the arm's base above the wheel-axis frame (Table 1 row 5); assumed: "
           "the thesis gives no figure, chosen so that the nozzle reaches the floor at z_q = 0",
       .number = [](Geometry& s) { return &s.hplat; }},
      {.name = "dbase",
       .unit = "m",
       .min = 0.0,
       .max = 0.5,
       .source = "wheel-axis centre to arm base (Table 1 row 7); assumed: no figure in the "
                 "thesis, the base at the platform's side",
       .number = [](Geometry& s) { return &s.dbase; }},
      {.name = "alpha",
       .unit = "rad",
       .min = -3.2,
       .max = 3.2,
       .source = "angle of the base offset (Table 1 rows 6, 8); assumed: 0, the base beside the "
                 "wheel axis",
       .number = [](Geometry& s) { return &s.alpha; }},
      {.name = "ee",
       .unit = "m",
       .min = -0.5,
       .max = 0.5,
       .source = "nozzle offset along the last frame's z, which points down (Table 1 row 12: it "
                 "lowers the nozzle, where eq. 4 raises it); assumed equal to hplat",
       .number = [](Geometry& s) { return &s.ee; }},
  };
  return keys;
}

// limits: the joints' strokes, speeds and accelerations. The speeds and accelerations go no
// lower than 1 mm/s (0.1 mm/s for the leadscrews) and 1 mrad/s: a part planned at them takes
// days already, and far below them the planner's durations overflow (1e-300 planned a job of
// 10^15 hours).
inline const std::vector<ConfigKey<JointLimits>>& limits_keys() {
  static const std::vector<ConfigKey<JointLimits>> keys = {
      {.name = "rot_q",
       .count = 2,
       .unit = "rad",
       .min = -6.3,
       .max = 6.3,
       .source = "stroke of the revolute joint; assumed: a half turn, the arm on the platform's "
                 "side",
       .number = [](JointLimits& s) { return &s.rot_q[0]; }},
      {.name = "z_q",
       .count = 2,
       .unit = "m",
       .min = -2.0,
       .max = 2.0,
       .source = "stroke of the vertical leadscrew; assumed: 15 cm of build height",
       .number = [](JointLimits& s) { return &s.z_q[0]; }},
      {.name = "r_q",
       .count = 2,
       .unit = "m",
       .min = -2.0,
       .max = 2.0,
       .source = "stroke of the horizontal leadscrew; assumed: 5 to 30 cm from the revolute axis "
                 "(r_q = 0 is a singularity)",
       .number = [](JointLimits& s) { return &s.r_q[0]; }},
      {.name = "velocity.v",
       .unit = "m/s",
       .min = 1e-3,
       .max = 10.0,
       .source = "platform speed; assumed: a third of the EMG30's rated 0.89 m/s on these wheels",
       .number = [](JointLimits& s) { return &s.velocity.v; }},
      {.name = "velocity.omega",
       .unit = "rad/s",
       .min = 1e-3,
       .max = 100.0,
       .source = "platform turn rate; assumed",
       .number = [](JointLimits& s) { return &s.velocity.omega; }},
      {.name = "velocity.rot_dot",
       .unit = "rad/s",
       .min = 0.01,
       .max = 100.0,
       .source = "revolute joint; from the EMG30's rated 170 rpm through the worm gear",
       .number = [](JointLimits& s) { return &s.velocity.rot_dot; }},
      {.name = "velocity.z_dot",
       .unit = "m/s",
       .min = 1e-4,
       .max = 10.0,
       .source = "vertical leadscrew; from 170 rpm and the lead",
       .number = [](JointLimits& s) { return &s.velocity.z_dot; }},
      {.name = "velocity.r_dot",
       .unit = "m/s",
       .min = 1e-3,
       .max = 10.0,
       .source = "horizontal leadscrew; from 170 rpm and the lead",
       .number = [](JointLimits& s) { return &s.velocity.r_dot; }},
      {.name = "acceleration.v",
       .unit = "m/s^2",
       .min = 1e-3,
       .max = 100.0,
       .source = "platform; assumed: no wheel slip on a smooth floor",
       .number = [](JointLimits& s) { return &s.acceleration.v; }},
      {.name = "acceleration.omega",
       .unit = "rad/s^2",
       .min = 1e-3,
       .max = 1000.0,
       .source = "platform; assumed",
       .number = [](JointLimits& s) { return &s.acceleration.omega; }},
      {.name = "acceleration.rot_dot",
       .unit = "rad/s^2",
       .min = 1e-3,
       .max = 1000.0,
       .source = "revolute joint; assumed",
       .number = [](JointLimits& s) { return &s.acceleration.rot_dot; }},
      {.name = "acceleration.z_dot",
       .unit = "m/s^2",
       .min = 1e-4,
       .max = 100.0,
       .source = "vertical leadscrew; assumed",
       .number = [](JointLimits& s) { return &s.acceleration.z_dot; }},
      {.name = "acceleration.r_dot",
       .unit = "m/s^2",
       .min = 1e-4,
       .max = 100.0,
       .source = "horizontal leadscrew; assumed",
       .number = [](JointLimits& s) { return &s.acceleration.r_dot; }},
  };
  return keys;
}

// dynamics: the arm's moving masses.
inline const std::vector<ConfigKey<ArmDynamics>>& dynamics_keys() {
  static const std::vector<ConfigKey<ArmDynamics>> keys = {
      {.name = "rot_mass",
       .unit = "kg",
       .min = 0.0,
       .max = 20.0,
       .source = "what the revolute joint turns besides the carriages; assumed",
       .number = [](ArmDynamics& s) { return &s.rot_mass; }},
      {.name = "rot_inertia",
       .unit = "kg*m^2",
       .min = 0.0,
       .max = 1.0,
       .source = "of the column about the revolute axis; assumed",
       .number = [](ArmDynamics& s) { return &s.rot_inertia; }},
      {.name = "z_mass",
       .unit = "kg",
       .min = 0.0,
       .max = 20.0,
       .source = "vertical carriage; assumed",
       .number = [](ArmDynamics& s) { return &s.z_mass; }},
      {.name = "r_mass",
       .unit = "kg",
       .min = 0.0,
       .max = 20.0,
       .source = "horizontal arm with the print head; assumed",
       .number = [](ArmDynamics& s) { return &s.r_mass; }},
      {.name = "r_inertia",
       .unit = "kg*m^2",
       .min = 0.0,
       .max = 1.0,
       .source = "of the horizontal arm about its centre of mass (vertical axis); assumed",
       .number = [](ArmDynamics& s) { return &s.r_inertia; }},
      {.name = "r_com",
       .unit = "m",
       .min = -0.5,
       .max = 0.5,
       .source = "the horizontal arm's centre of mass, from the nozzle axis towards the column; "
                 "assumed",
       .number = [](ArmDynamics& s) { return &s.r_com; }},
  };
  return keys;
}

// control.ik: the split of the motion between platform and arm.
inline const std::vector<ConfigKey<IkConfig>>& ik_keys() {
  static const std::vector<ConfigKey<IkConfig>> keys = {
      {.name = "yaw_task",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source = "0: the nozzle's position is the task (its yaw is free: a round nozzle), 1: "
                 "position and yaw",
       .integer = [](IkConfig& s) { return &s.yaw_task; }},
      {.name = "kp_period",
       .unit = "1",
       .min = 0.0,
       .max = 0.99,
       .min_open = true,
       .source = "K_P*T of the closed-loop IK (eq. 12): the error shrinks by (1 - K_P*T) per "
                 "period",
       .number = [](IkConfig& s) { return &s.kp_period; }},
      {.name = "sigma_threshold",
       .unit = "1",
       .min = 0.0,
       .max = 10.0,
       .min_open = true,
       .source = "damping starts when the smallest singular value falls below this (Chiaverini "
                 "1994)",
       .number = [](IkConfig& s) { return &s.sigma_threshold; }},
      {.name = "damping_max",
       .unit = "1",
       .min = 0.0,
       .max = 10.0,
       .source = "largest damping factor, reached at the singularity",
       .number = [](IkConfig& s) { return &s.damping_max; }},
      {.name = "weight_v",
       .unit = "1",
       .min = 1e-3,
       .max = 1e6,
       .source = "cost of platform speed against the arm joints' (the platform is the less "
                 "precise actuator); at least 1e-3, the platform a thousand times cheaper than "
                 "the arm (near 1e-300 the weighted solve loses the nozzle: 39 m off)",
       .number = [](IkConfig& s) { return &s.weight_v; }},
      {.name = "weight_omega",
       .unit = "1",
       .min = 1e-3,
       .max = 1e6,
       .source = "cost of platform turning; at least 1e-3, as weight_v",
       .number = [](IkConfig& s) { return &s.weight_omega; }},
      {.name = "posture_gain",
       .unit = "1/s",
       .min = 0.0,
       .max = 100.0,
       .source = "null-space pull towards the preferred arm posture",
       .number = [](IkConfig& s) { return &s.posture_gain; }},
      {.name = "rot_preferred",
       .unit = "rad",
       .min = -6.3,
       .max = 6.3,
       .source = "preferred revolute angle (inside limits.rot_q)",
       .number = [](IkConfig& s) { return &s.rot_preferred; }},
      {.name = "r_preferred",
       .unit = "m",
       .min = -2.0,
       .max = 2.0,
       .source = "preferred horizontal reach (inside limits.r_q)",
       .number = [](IkConfig& s) { return &s.r_preferred; }},
      {.name = "leash",
       .unit = "m",
       .min = 0.015,
       .max = 2.0,
       .source = "how far the nozzle may go before it drags the platform (smaller features are "
                 "printed by the arm alone)",
       .number = [](IkConfig& s) { return &s.leash; }},
      {.name = "guide_omega",
       .unit = "rad/s",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "natural frequency of the platform's reference (critically damped)",
       .number = [](IkConfig& s) { return &s.guide_omega; }},
      {.name = "heading_omega",
       .unit = "rad/s",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "natural frequency of the reference heading",
       .number = [](IkConfig& s) { return &s.heading_omega; }},
      {.name = "max_turn_rate",
       .unit = "rad/s",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "fastest turn of the reference heading",
       .number = [](IkConfig& s) { return &s.max_turn_rate; }},
      {.name = "max_turn_accel",
       .unit = "rad/s^2",
       .min = 0.0,
       .max = 1000.0,
       .min_open = true,
       .source = "largest angular acceleration of the reference heading",
       .number = [](IkConfig& s) { return &s.max_turn_accel; }},
  };
  return keys;
}

}  // namespace mmprint::kinematics
