// The G-code's sections of the configuration: where the part lands in the world (part) and how
// the file is read (gcode). The structs carry their defaults; the tables their keys' units,
// ranges and sources.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"

namespace mmprint {

// Where the G-code's origin lands in the world: p_world = origin + Rz(yaw)·p_gcode.
// By default the robot prints where it stands: the centre of a 200-mm bed (100, 100 mm, where
// slicers put a part) lands under the nozzle's start, (0, −0.275) m with the default pose and
// arm, so the bed's origin is at (−0.1, −0.375) and Z = 0 on the floor.
struct PartPlacement {
  Eigen::Vector3d origin{-0.1, -0.375, 0.0};  // [m] world
  double yaw = 0.0;                           // [rad] about world Z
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
  double arc_tolerance = 0.01e-3;      // [m] max sagitta of the chords of G2/G3
  double default_feed = 25e-3;         // [m/s] feed before the first F word (Marlin: 1500 mm/min)
  int extruders = 1;                   // [1] number of tools: T0..T(n-1)
  double max_coordinate = 100.0;       // [m] |X|, |Y|, |Z|, |I|, |J|, |R| beyond this is absurd
  double max_job_duration = 604800.0;  // [s] a job planned longer than this is refused (a week)
  double max_hotend_temperature = 300.0;  // [°C]
  double max_bed_temperature = 130.0;     // [°C]
  FirmwareRetraction retraction;
};

}  // namespace mmprint

namespace mmprint::gcode {

// part: the G-code origin in the world.
inline const std::vector<ConfigKey<PartPlacement>>& part_keys() {
  static const std::vector<ConfigKey<PartPlacement>> keys = {
      {.name = "origin",
       .count = 3,
       .unit = "m",
       .min = -100.0,
       .max = 100.0,
       .source = "where the G-code origin lands in the world (p_world = origin + Rz(yaw)·p_gcode); "
                 "default: the "
                 "centre of a 200-mm bed (100, 100 mm) under the nozzle's start with the default "
                 "pose and "
                 "arm",
       .number = [](PartPlacement& s) { return &s.origin[0]; }},
      {.name = "yaw",
       .unit = "rad",
       .min = -10.0,
       .max = 10.0,
       .source = "rotation of the part about world Z",
       .number = [](PartPlacement& s) { return &s.yaw; }},
  };
  return keys;
}

// gcode: how the file is read.
inline const std::vector<ConfigKey<GcodeConfig>>& gcode_keys() {
  static const std::vector<ConfigKey<GcodeConfig>> keys = {
      {.name = "arc_tolerance",
       .unit = "m",
       .min = 1e-7,
       .max = 1e-3,
       .source = "largest sagitta of the chords that replace a G2/G3 arc; 0.01 mm as Marlin's arc "
                 "tolerance",
       .number = [](GcodeConfig& s) { return &s.arc_tolerance; }},
      {.name = "default_feed",
       .unit = "m/s",
       .min = 1e-4,
       .max = 10.0,
       .source = "feed before the file's first F word; Marlin's default, 1500 mm/min",
       .number = [](GcodeConfig& s) { return &s.default_feed; }},
      {.name = "extruders",
       .unit = "1",
       .min = 1,
       .max = 16,
       .source = "number of tools, T0..T(n-1); the thesis robot has one print head",
       .integer = [](GcodeConfig& s) { return &s.extruders; }},
      {.name = "max_coordinate",
       .unit = "m",
       .min = 0.0,
       .max = 1e6,
       .min_open = true,
       .source = "a coordinate beyond this is refused as absurd; assumed: a print 100 m across is "
                 "a mistake",
       .number = [](GcodeConfig& s) { return &s.max_coordinate; }},
      {.name = "max_job_duration",
       .unit = "s",
       .min = 1.0,
       .max = 31557600.0,
       .source = "a job planned to last longer is refused at the line that crosses it, before "
                 "its output fills the disk; assumed: a print longer than a week (F0.0001, hours "
                 "of dwells) is a mistake — raise it for one that is not",
       .number = [](GcodeConfig& s) { return &s.max_job_duration; }},
      {.name = "max_hotend_temperature",
       .unit = "degC",
       .min = 0.0,
       .max = 1000.0,
       .min_open = true,
       .source = "hotend targets above this are refused; assumed: the limit of a PTFE-lined "
                 "hotend",
       .number = [](GcodeConfig& s) { return &s.max_hotend_temperature; }},
      {.name = "max_bed_temperature",
       .unit = "degC",
       .min = 0.0,
       .max = 1000.0,
       .min_open = true,
       .source = "bed targets above this are refused; assumed (the robot prints on the floor)",
       .number = [](GcodeConfig& s) { return &s.max_bed_temperature; }},
      {.name = "retraction.length",
       .unit = "m",
       .min = 0.0,
       .max = 0.1,
       .source = "filament pulled back by G10 (M207 S); Marlin's default",
       .number = [](GcodeConfig& s) { return &s.retraction.length; }},
      {.name = "retraction.speed",
       .unit = "m/s",
       .min = 0.0,
       .max = 1.0,
       .min_open = true,
       .source = "filament speed of G10 (M207 F)",
       .number = [](GcodeConfig& s) { return &s.retraction.speed; }},
      {.name = "retraction.zlift",
       .unit = "m",
       .min = 0.0,
       .max = 0.1,
       .source = "nozzle lift of G10, undone by G11 (M207 Z)",
       .number = [](GcodeConfig& s) { return &s.retraction.zlift; }},
      {.name = "retraction.unretract_extra",
       .unit = "m",
       .min = -0.1,
       .max = 0.1,
       .source = "extra filament pushed by G11 (M208 S)",
       .number = [](GcodeConfig& s) { return &s.retraction.unretract_extra; }},
      {.name = "retraction.unretract_speed",
       .unit = "m/s",
       .min = 0.0,
       .max = 1.0,
       .min_open = true,
       .source = "filament speed of G11 (M208 F)",
       .number = [](GcodeConfig& s) { return &s.retraction.unretract_speed; }},
      {.name = "retraction.swap_length",
       .unit = "m",
       .min = 0.0,
       .max = 0.5,
       .source = "filament pulled back by G10 S1 (tool swap)",
       .number = [](GcodeConfig& s) { return &s.retraction.swap_length; }},
  };
  return keys;
}

}  // namespace mmprint::gcode
