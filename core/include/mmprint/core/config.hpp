// The robot's configuration: one YAML file, a complete default built in.
//
// Every key is described once, in the schema table of config.cpp (name, unit, range, source);
// loading, validation and `mmprint config show` all come from that table, so a key cannot be
// read under one name and printed under another.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/core/job.hpp"
#include "mmprint/core/robot_config.hpp"

namespace mmprint {

// Where the G-code's origin lands in the world: p_world = origin + Rz(yaw)·p_gcode.
// By default the robot prints where it stands: the centre of a 200-mm bed (100, 100 mm, where
// slicers put a part) lands under the nozzle's start, (0, −0.275) m with the default pose and
// arm, so the bed's origin is at (−0.1, −0.375) and Z = 0 on the floor.
struct PartPlacement {
  Eigen::Vector3d origin{-0.1, -0.375, 0.0};  // [m] world
  double yaw = 0.0;                                  // [rad] about world Z
};

// G10/G11 firmware retraction (Marlin's M207/M208 set these at run time).
struct FirmwareRetraction {
  double length = 0.8e-3;          // [m] filament pulled back by G10
  double speed = 35e-3;            // [m/s] filament speed of G10
  double zlift = 0.0;              // [m] nozzle lift with G10, lowered again by G11
  double unretract_extra = 0.0;    // [m] extra filament pushed by G11
  double unretract_speed = 35e-3;  // [m/s] filament speed of G11
  double swap_length = 13e-3;      // [m] G10 S1 (tool-swap) retraction
};

struct GcodeConfig {
  double arc_tolerance = 0.01e-3;  // [m] max sagitta of the chords of G2/G3
  double default_feed = 25e-3;     // [m/s] feed before the first F word (Marlin: 1500 mm/min)
  int extruders = 1;               // [1] number of tools: T0..T(n-1)
  double max_coordinate = 100.0;   // [m] |X|, |Y|, |Z|, |I|, |J|, |R| beyond this is absurd
  double max_hotend_temperature = 300.0;  // [°C]
  double max_bed_temperature = 130.0;     // [°C]
  FirmwareRetraction retraction;
};

struct Config {
  Geometry geometry;
  PlatformConfig platform;
  JointLimits limits;
  DriveConfig drive;
  MotorConfig motor;
  ArmDynamics dynamics;
  ControlConfig control;
  PartPlacement part;
  GcodeConfig gcode;
  PrintHeadConfig print_head;
  SimConfig sim;
  VisionConfig vision;
  MotionLimits motion = default_motion_limits();

  static MotionLimits default_motion_limits();
};

// The built-in default configuration (the thesis robot).
Config default_config();

// Reads a YAML file over the built-in defaults: keys that are absent keep their default (a
// key given without a value is an error).
// Throws ConfigError naming the file place and the key for unknown keys, wrong types,
// out-of-range or inconsistent values.
Config load_config(const std::filesystem::path& file);

// Same, from YAML text; `name` is used in messages.
Config parse_config(std::string_view yaml_text, const std::string& name);

// Checks the cross-key consistency rules (each value's own range is checked on load).
void validate(const Config& config);

// The effective configuration as YAML, with the unit and meaning of each key as a comment.
std::string to_yaml(const Config& config);

// A configuration file's YAML text (`name` in messages) with each of `keys` (dotted, from the
// schema) set to its value in `values`; every other key keeps its value, the comments do not
// survive (the tree is written anew). The result is checked by parsing it. Throws ConfigError
// for text that is not a configuration, and for a key not in the schema.
std::string set_config_keys(std::string_view yaml_text, const std::string& name,
                            const Config& values, const std::vector<std::string>& keys);

}  // namespace mmprint
