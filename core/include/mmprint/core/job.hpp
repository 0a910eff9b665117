// The neutral items of a print job: straight Moves of the nozzle in the world and the
// Actions between them. gcode/ produces them; the planner and the host consume them without
// knowing anything about G-code. All quantities SI; filament lengths in metres.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

namespace mmprint {

enum class MoveKind : std::uint8_t {
  travel,     // the nozzle moves, the filament does not
  extrude,    // the nozzle moves and filament is pushed
  retract,    // filament is pulled back (with or without nozzle motion)
  unretract,  // filament is pushed without nozzle motion (prime after a retraction)
};
std::string_view to_string(MoveKind kind);

// Which command produced a Move (for diagnostics and statistics).
enum class MoveSource : std::uint8_t { linear, arc, home, firmware_retract };

// One straight piece of nozzle motion, world frame, machine coordinates after G92 shifts
// are undone and the part placement applied.
struct Move {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // [m] world
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    // [m] world
  double de = 0.0;         // [m] filament change of this move, as commanded (no flow factor)
  double e = 0.0;          // [m] cumulative commanded filament at the end of the move
  double feed = 0.0;       // [m/s] requested speed along the path (of the filament if only E moves)
  double accel = 0.0;      // [m/s²] acceleration in force for this kind of move (M204)
  double flow = 1.0;       // [1] extrusion multiplier in force (M221); the extruder applies it
  std::uint64_t line = 0;  // 1-based source line
  std::uint8_t extruder = 0;
  MoveKind kind = MoveKind::travel;
  MoveSource source = MoveSource::linear;

  double length() const { return (end - start).norm(); }  // [m]
};

// The machine's Cartesian limits in force (M201/M203/M204/M205 within the configuration).
struct MotionLimits {
  double max_velocity_xy = 0.0;     // [m/s]
  double max_velocity_z = 0.0;      // [m/s]
  double max_velocity_e = 0.0;      // [m/s] filament
  double max_accel_xy = 0.0;        // [m/s²]
  double max_accel_z = 0.0;         // [m/s²]
  double max_accel_e = 0.0;         // [m/s²] filament
  double accel_print = 0.0;         // [m/s²] M204 P
  double accel_travel = 0.0;        // [m/s²] M204 T
  double accel_retract = 0.0;       // [m/s²] M204 R
  double junction_deviation = 0.0;  // [m] M205 J
  double min_feed_print = 0.0;      // [m/s] M205 S
  double min_feed_travel = 0.0;     // [m/s] M205 T
};

enum class ActionKind : std::uint8_t {
  dwell,           // value: [s]
  temperature,     // heater, index, value: target [°C], wait: wait until reached
  fan,             // index, value: speed fraction 0..1
  message,         // text (M117)
  emergency_stop,  // M112: the job ends here
  progress,        // value: percent done (<0 unknown), value2: remaining [s] (<0 unknown)
  layer_change,    // index: layer number (0-based), value: layer z [m] world (NaN unknown)
  feature,         // text: the slicer's feature type (";TYPE:")
  tool_change,     // index: new extruder
  motors_off,      // M84/M18 (value: idle timeout [s] if set instead, else NaN)
  sync,            // M400: wait until all moves are done
  limits,          // limits: the motion limits now in force
};
std::string_view to_string(ActionKind kind);

enum class Heater : std::uint8_t { hotend, bed };

struct Action {
  ActionKind kind = ActionKind::sync;
  std::uint64_t line = 0;  // 1-based source line
  double value = 0.0;
  double value2 = 0.0;
  int index = 0;
  Heater heater = Heater::hotend;
  bool wait = false;
  bool inferred = false;  // layer_change: found from the geometry, not from a slicer tag
  std::string text;
  MotionLimits limits;
};

}  // namespace mmprint
