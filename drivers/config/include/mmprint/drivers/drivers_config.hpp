// The drivers' sections of the configuration: the hardware the host drives — the platform's
// wheels, the drive trains, the EMG30 motors, the MD25 boards, the print head's extruder. The
// structs carry their defaults; the tables their keys' units, ranges and sources.
#pragma once

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"

namespace mmprint {

struct PlatformConfig {
  double wheel_radius = 0.05;  // [m]
  double track_width = 0.25;   // [m] distance between the wheels' contact points
  Eigen::Vector3d initial_pose = Eigen::Vector3d::Zero();  // [m, m, rad] x_q, y_q, θ_q at start
  Eigen::Vector3d initial_arm{0.0, 0.005, 0.175};          // [rad, m, m] rot_q, z_q, r_q at start
};

// How each motor's output shaft moves its joint.
struct DriveConfig {
  double worm_ratio = 30.0;  // [1] motor output turns per turn of the revolute joint
  double lead_z = 8e-3;      // [m/rev] vertical leadscrew travel per turn
  double lead_r = 8e-3;      // [m/rev] horizontal leadscrew travel per turn
  // [rad, m, m] the drives' backlash as measured on the robot: the host's estimate of each
  // joint keeps the gap between motor and joint (0: none compensated).
  double backlash[3] = {3e-3, 0.05e-3, 0.05e-3};
};

// EMG30 gear motor, at its output shaft (after the 30:1 gearbox).
struct MotorConfig {
  double voltage = 12.0;             // [V] rated
  double rated_speed = 17.802358;    // [rad/s] 170 rpm
  double no_load_speed = 22.619467;  // [rad/s] 216 rpm
  double rated_torque = 0.1471;      // [N·m] 1.5 kg·cm
  double stall_current = 2.5;        // [A]
  double encoder_counts = 360.0;     // [1/rev] counts per output revolution
};

// The MD25 boards as the host drives them (drivers/md25_interface.hpp).
struct Md25Config {
  // [rad/s] output-shaft speed of one step of the speed byte, with the boards' speed
  // regulation on (thesis eq. 40: 0.02546479 rev/s)
  double speed_per_step = 0.02546479 * 2 * std::numbers::pi;
  int regulation = 1;     // [1] 1: the boards regulate each motor's speed from its encoder (the
                          //     byte is a speed); 0: the byte is the H-bridge's duty
  int acceleration = 10;  // [1] register 14: steps the applied speed moves per 25 ms, 1 … 10
  int timeout = 1;        // [1] 1: a board stops its motors after 2 s without communication
};

// The print head on the bridge: its extruder's stepper (STEP/DIR on the Arduino).
struct PrintHeadConfig {
  double extruder_steps = 93000.0;  // [1/m] steps per metre of filament (93 per mm: an MK8-style
                                    // drive gear at 1/16 microstepping; assumed)
  double nozzle_diameter = 0.4e-3;    // [m]
  double filament_diameter = 1.75e-3;  // [m]
  // A line's cross-section (filament volume per length of path) above this is a file sliced
  // for another nozzle or filament, or an E mode misread. Klipper's 4 × nozzle² (0.64 mm²)
  // refuses the Original Prusa MK3S's own intro line (12.5 mm of filament over 40 mm:
  // 0.752 mm²); the thickest line in the start G-code of the single-extruder printer profiles
  // PrusaSlicer 2.5 ships is 0.802 mm² (Artillery's purge). 1.0 mm² passes them by a quarter.
  double max_extrude_cross_section = 1.0e-6;  // [m²]
  double max_extrude_only_distance = 0.05;     // [m] of filament, without moving X or Y (Klipper)
};

}  // namespace mmprint

namespace mmprint::drivers {

// platform: the wheels, and where the robot stands at the start.
inline const std::vector<ConfigKey<PlatformConfig>>& platform_keys() {
  static const std::vector<ConfigKey<PlatformConfig>> keys = {
      {.name = "wheel_radius",
       .unit = "m",
       .min = 0.005,
       .max = 1.0,
       .source = "wheel radius; datasheet: the 100 mm wheels of the EMG30/MD25 drive kit",
       .number = [](PlatformConfig& s) { return &s.wheel_radius; }},
      {.name = "track_width",
       .unit = "m",
       .min = 0.02,
       .max = 5.0,
       .source = "distance between the wheels' contact lines; assumed for the Rasteirinho "
                 "platform",
       .number = [](PlatformConfig& s) { return &s.track_width; }},
      {.name = "initial_pose",
       .count = 3,
       .unit = "m, m, rad",
       .min = -100.0,
       .max = 100.0,
       .source = "x_q, y_q, theta_q of the wheel-axis centre at the start (world frame)",
       .number = [](PlatformConfig& s) { return &s.initial_pose[0]; }},
      {.name = "initial_arm",
       .count = 3,
       .unit = "rad, m, m",
       .min = -6.3,
       .max = 6.3,
       .source = "rot_q, z_q, r_q of the arm at the start (inside their strokes); assumed: the "
                 "preferred posture, the nozzle 5 mm above the floor",
       .number = [](PlatformConfig& s) { return &s.initial_arm[0]; }},
  };
  return keys;
}

// drive: how each motor moves its joint.
inline const std::vector<ConfigKey<DriveConfig>>& drive_keys() {
  static const std::vector<ConfigKey<DriveConfig>> keys = {
      {.name = "worm_ratio",
       .unit = "1",
       .min = 1.0,
       .max = 1000.0,
       .source = "motor turns per turn of the revolute joint (thesis: a worm-and-wheel set); "
                 "assumed 30:1",
       .number = [](DriveConfig& s) { return &s.worm_ratio; }},
      {.name = "lead_z",
       .unit = "m/rev",
       .min = 1e-4,
       .max = 0.1,
       .source = "travel per turn of the vertical leadscrew; assumed: a T8 screw of 8 mm lead",
       .number = [](DriveConfig& s) { return &s.lead_z; }},
      {.name = "lead_r",
       .unit = "m/rev",
       .min = 1e-4,
       .max = 0.1,
       .source = "travel per turn of the horizontal leadscrew; assumed: as lead_z",
       .number = [](DriveConfig& s) { return &s.lead_r; }},
      {.name = "backlash",
       .count = 3,
       .unit = "rad, m, m",
       .min = 0.0,
       .max = 0.01,
       .source =
           "backlash of the revolute drive and the two leadscrews as measured on the robot: "
           "the host estimates each joint through this gap (0 = not compensated); the simulator's "
           "own gap is sim.joints.backlash",
       .number = [](DriveConfig& s) { return &s.backlash[0]; }},
  };
  return keys;
}

// motor: the EMG30, at its output shaft.
inline const std::vector<ConfigKey<MotorConfig>>& motor_keys() {
  static const std::vector<ConfigKey<MotorConfig>> keys = {
      {.name = "voltage",
       .unit = "V",
       .min = 3.0,
       .max = 48.0,
       .source = "EMG30 rated voltage (datasheet)",
       .number = [](MotorConfig& s) { return &s.voltage; }},
      {.name = "rated_speed",
       .unit = "rad/s",
       .min = 0.1,
       .max = 200.0,
       .source = "EMG30 rated output speed, 170 rpm (datasheet)",
       .number = [](MotorConfig& s) { return &s.rated_speed; }},
      {.name = "no_load_speed",
       .unit = "rad/s",
       .min = 0.1,
       .max = 200.0,
       .source = "EMG30 no-load output speed, 216 rpm (datasheet)",
       .number = [](MotorConfig& s) { return &s.no_load_speed; }},
      {.name = "rated_torque",
       .unit = "N*m",
       .min = 1e-3,
       .max = 100.0,
       .source = "EMG30 rated torque, 1.5 kg*cm (datasheet)",
       .number = [](MotorConfig& s) { return &s.rated_torque; }},
      {.name = "stall_current",
       .unit = "A",
       .min = 0.1,
       .max = 100.0,
       .source = "EMG30 stall current (datasheet)",
       .number = [](MotorConfig& s) { return &s.stall_current; }},
      {.name = "encoder_counts",
       .unit = "1/rev",
       .min = 1.0,
       .max = 1e6,
       .source = "EMG30 encoder counts per output revolution (datasheet)",
       .number = [](MotorConfig& s) { return &s.encoder_counts; }},
  };
  return keys;
}

// md25: the boards as the host drives them.
inline const std::vector<ConfigKey<Md25Config>>& md25_keys() {
  static const std::vector<ConfigKey<Md25Config>> keys = {
      {.name = "speed_per_step",
       .unit = "rad/s",
       .min = 1e-3,
       .max = 1.0,
       .source = "output-shaft speed of one step of the MD25's speed byte with its regulation on; "
                 "thesis eq. 40: 0.02546479 rev/s (MD25 mode 0: offset binary, 128 ± steps)",
       .number = [](Md25Config& s) { return &s.speed_per_step; }},
      {.name = "regulation",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source =
           "1: the boards regulate each motor's speed from its encoder, the byte is a speed "
           "(the MD25's default); 0: the byte is the H-bridge's duty, and the arm's loads are fed "
           "forward as voltage (eq. 37)",
       .integer = [](Md25Config& s) { return &s.regulation; }},
      {.name = "acceleration",
       .unit = "1",
       .min = 5,
       .max = 10,
       .source = "register 14: the applied speed moves this many steps every 25 ms (MD25 "
                 "documentation: 1 slowest … 10 fastest)",
       .integer = [](Md25Config& s) { return &s.acceleration; }},
      {.name = "timeout",
       .unit = "1",
       .min = 0,
       .max = 1,
       .source = "1: each board stops its motors after 2 s without communication (the MD25's "
                 "default)",
       .integer = [](Md25Config& s) { return &s.timeout; }},
  };
  return keys;
}

// print_head: the extruder's stepper on the bridge.
inline const std::vector<ConfigKey<PrintHeadConfig>>& print_head_keys() {
  static const std::vector<ConfigKey<PrintHeadConfig>> keys = {
      {.name = "extruder_steps",
       .unit = "1/m",
       .min = 1.0,
       .max = 1e7,
       .source = "extruder steps per metre of filament (93 per mm: an MK8-style drive gear at "
                 "1/16 microstepping; assumed)",
       .number = [](PrintHeadConfig& s) { return &s.extruder_steps; }},
      {.name = "nozzle_diameter",
       .unit = "m",
       .min = 0.1e-3,
       .max = 2e-3,
       .source = "the nozzle's bore (0.4 mm: the common E3D V6 nozzle; assumed)",
       .number = [](PrintHeadConfig& s) { return &s.nozzle_diameter; }},
      {.name = "filament_diameter",
       .unit = "m",
       .min = 1e-3,
       .max = 3.5e-3,
       .source = "the filament's diameter (1.75 mm, the slicers' default; 2.85 mm is the other "
                 "size sold)",
       .number = [](PrintHeadConfig& s) { return &s.filament_diameter; }},
      {.name = "max_extrude_cross_section",
       .unit = "m^2",
       .min = 0.01e-6,
       .max = 100e-6,
       .source = "the widest line a move may extrude, filament volume per length of path: a file "
                 "above it is refused at its line (1 mm²: the stock slicer profiles' intro and "
                 "purge lines, up to 0.80 mm², pass; Klipper's 4 × nozzle_diameter², 0.64 mm², "
                 "refuses the Prusa MK3S's; raise it with the nozzle)",
       .number = [](PrintHeadConfig& s) { return &s.max_extrude_cross_section; }},
      {.name = "max_extrude_only_distance",
       .unit = "m",
       .min = 1e-3,
       .max = 10.0,
       .source = "the most filament a move may push or pull without moving X or Y: a longer one "
                 "is refused at its line (Klipper's default, 50 mm; a filament change's unload "
                 "needs more)",
       .number = [](PrintHeadConfig& s) { return &s.max_extrude_only_distance; }},
  };
  return keys;
}

}  // namespace mmprint::drivers
