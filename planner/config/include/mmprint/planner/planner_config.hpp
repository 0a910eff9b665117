// The planner's section of the configuration: the machine's motion limits (motion), which the
// G-code's M201/M203/M204/M205 may lower but never raise. Their type is core's (job.hpp); the
// defaults and the table of keys are the planner's.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "mmprint/core/config_schema.hpp"
#include "mmprint/core/job.hpp"

namespace mmprint::planner {

// Assumed until the robot model bounds them by its joints: a nozzle speed a differential-drive
// platform with EMG30 wheels keeps with margin (170 rpm on 50 mm wheels is 0.9 m/s), a
// leadscrew-limited Z, and Marlin's defaults for the extruder and the junction deviation.
inline MotionLimits default_motion_limits() {
  return {.max_velocity_xy = 0.15,
          .max_velocity_z = 0.008,
          .max_velocity_e = 0.12,
          .max_accel_xy = 1.5,
          .max_accel_z = 0.2,
          .max_accel_e = 5.0,
          .accel_print = 1.0,
          .accel_travel = 1.25,
          .accel_retract = 5.0,
          .junction_deviation = 0.013e-3,
          .min_feed_print = 0.0,
          .min_feed_travel = 0.0};
}

// motion: the nozzle's and the filament's limits.
inline const std::vector<ConfigKey<MotionLimits>>& motion_keys() {
  static const std::vector<ConfigKey<MotionLimits>> keys = {
      {.name = "max_velocity.xy",
       .unit = "m/s",
       .min = 0.0,
       .max = 10.0,
       .min_open = true,
       .source = "nozzle speed in the horizontal plane; M203 X/Y are capped here; assumed, half "
                 "the platform's limit",
       .number = [](MotionLimits& s) { return &s.max_velocity_xy; }},
      {.name = "max_velocity.z",
       .unit = "m/s",
       .min = 0.0,
       .max = 10.0,
       .min_open = true,
       .source = "nozzle vertical speed; M203 Z is capped here",
       .number = [](MotionLimits& s) { return &s.max_velocity_z; }},
      {.name = "max_velocity.e",
       .unit = "m/s",
       .min = 0.0,
       .max = 10.0,
       .min_open = true,
       .source = "filament speed; M203 E is capped here",
       .number = [](MotionLimits& s) { return &s.max_velocity_e; }},
      {.name = "max_acceleration.xy",
       .unit = "m/s^2",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "horizontal nozzle acceleration; M201 X/Y and M204 are capped here",
       .number = [](MotionLimits& s) { return &s.max_accel_xy; }},
      {.name = "max_acceleration.z",
       .unit = "m/s^2",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "vertical nozzle acceleration; M201 Z is capped here",
       .number = [](MotionLimits& s) { return &s.max_accel_z; }},
      {.name = "max_acceleration.e",
       .unit = "m/s^2",
       .min = 0.0,
       .max = 1000.0,
       .min_open = true,
       .source = "filament acceleration; M201 E and M204 R are capped here",
       .number = [](MotionLimits& s) { return &s.max_accel_e; }},
      {.name = "acceleration.print",
       .unit = "m/s^2",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "acceleration of extruding moves until M204 P",
       .number = [](MotionLimits& s) { return &s.accel_print; }},
      {.name = "acceleration.travel",
       .unit = "m/s^2",
       .min = 0.0,
       .max = 100.0,
       .min_open = true,
       .source = "acceleration of travel moves until M204 T",
       .number = [](MotionLimits& s) { return &s.accel_travel; }},
      {.name = "acceleration.retract",
       .unit = "m/s^2",
       .min = 0.0,
       .max = 1000.0,
       .min_open = true,
       .source = "filament acceleration of retractions until M204 R",
       .number = [](MotionLimits& s) { return &s.accel_retract; }},
      {.name = "junction_deviation",
       .unit = "m",
       .min = 0.0,
       .max = 0.01,
       .source = "corner speed model (Marlin/Klipper); M205 J is capped here",
       .number = [](MotionLimits& s) { return &s.junction_deviation; }},
      {.name = "min_feed.print",
       .unit = "m/s",
       .min = 0.0,
       .max = 1.0,
       .source = "slowest extruding feed (M205 S)",
       .number = [](MotionLimits& s) { return &s.min_feed_print; }},
      {.name = "min_feed.travel",
       .unit = "m/s",
       .min = 0.0,
       .max = 1.0,
       .source = "slowest travel feed (M205 T)",
       .number = [](MotionLimits& s) { return &s.min_feed_travel; }},
  };
  return keys;
}

}  // namespace mmprint::planner
