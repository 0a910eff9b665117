// The robot's configuration: one YAML file, a complete default built in.
//
// Each library owns its sections — the structs with their defaults and the table of their
// keys (name, unit, range, source) — in its config/ headers: kinematics (geometry, limits,
// dynamics, control.ik), drivers (platform, drive, motor, md25, print_head), control
// (control), gcode (part, gcode), planner (motion), runtime (print), sim (sim), vision (vision). Loading,
// validation and `mmprint config show` are made of those tables alone, so a key cannot be
// read under one name and printed under another.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/control/control_config.hpp"
#include "mmprint/core/job.hpp"
#include "mmprint/drivers/drivers_config.hpp"
#include "mmprint/gcode/gcode_config.hpp"
#include "mmprint/kinematics/kinematics_config.hpp"
#include "mmprint/planner/planner_config.hpp"
#include "mmprint/runtime/runtime_config.hpp"
#include "mmprint/sim/sim_config.hpp"
#include "mmprint/vision/vision_config.hpp"

namespace mmprint {

struct Config {
  Geometry geometry;
  PlatformConfig platform;
  JointLimits limits;
  DriveConfig drive;
  MotorConfig motor;
  Md25Config md25;
  ArmDynamics dynamics;
  ControlConfig control;
  PartPlacement part;
  GcodeConfig gcode;
  PrintHeadConfig print_head;
  SimConfig sim;
  VisionConfig vision;
  MotionLimits motion = planner::default_motion_limits();
  PrintConfig print;
};

// One key of the whole configuration: its section's description (ConfigKey) with its path
// from the top and the way to its value.
struct ConfigEntry {
  std::string key;  // "sim.md25.regulation_gain"
  int count = 1;
  bool whole = false;  // integers only
  std::string unit;
  double min = 0, max = 0;
  bool min_open = false;
  std::string source;
  std::function<double*(Config&)> number;  // exactly one of these five
  std::function<int*(Config&)> integer;
  std::function<std::string*(Config&)> text;
  std::function<std::vector<std::array<double, 4>>*(Config&)> rows;
  std::function<std::vector<ConfigRecord>*(Config&)> records;
  const std::vector<RecordKind>* kinds = nullptr;
  int max_rows = 0;
};

// Every key, section by section, in the order `config show` writes them.
const std::vector<ConfigEntry>& config_entries();

// The built-in default configuration (the thesis robot).
Config default_config();

// The largest configuration file read: far above the largest real one (a map of 100 000
// targets, the most vision.targets takes, is about 5 MB).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{16} << 20;

// Reads a YAML file over the built-in defaults: keys that are absent keep their default (a
// key given without a value is an error). The file must be a regular one (not a directory, a
// device or a FIFO) of at most kMaxConfigBytes.
// Throws ConfigError naming the file place and the key for unknown keys, wrong types,
// out-of-range or inconsistent values.
Config load_config(const std::filesystem::path& file);

// Same, from YAML text; `name` is used in messages.
Config parse_config(std::string_view yaml_text, const std::string& name);

// Checks the cross-key consistency rules (each value's own range is checked on load).
void validate(const Config& config);

// The effective configuration as YAML, with the unit and meaning of each key as a comment.
std::string to_yaml(const Config& config);

// Every key with its unit, the range it is read in and its value in `config`: a table to
// read (aligned, with each key's source below it), or with `tsv` one tab-separated line a
// key for scripts — key, kind (number, integer, text, rows), count, unit, min, min_open (1:
// min itself refused), max (a text's length, a list's rows), value (a list's numbers
// space-separated; a list of rows as their count).
std::string key_table(const Config& config, bool tsv);

// A configuration file's YAML text (`name` in messages) with each of `keys` (dotted, from the
// schema) set to its value in `values`; every other key keeps its value, the comments do not
// survive (the tree is written anew). The result is checked by parsing it. Throws ConfigError
// for text that is not a configuration, and for a key not in the schema.
std::string set_config_keys(std::string_view yaml_text, const std::string& name,
                            const Config& values, const std::vector<std::string>& keys);

}  // namespace mmprint
