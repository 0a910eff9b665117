// The speed and acceleration a single move may reach along its path under the machine's
// Cartesian limits: its feed, each axis' velocity and acceleration projected on the move's
// direction, and the extruder's for the filament it pushes per metre of path.
#pragma once

#include "mmprint/core/job.hpp"

namespace mmprint::planner {

struct Cruise {
  double v = 0;  // [m/s] along the path (of the filament for an E-only move)
  double a = 0;  // [m/s²]
};

// length: the move's nozzle path [m] (0 for an E-only move).
Cruise cruise_limits(const Move& move, double length, const MotionLimits& limits);

}  // namespace mmprint::planner
