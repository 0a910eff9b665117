// G-code interpreter: Marlin's modal state machine, from lexed lines to world-frame Moves and
// Actions (mmprint/core/job.hpp).
//
// Modal state as on Marlin 2.1: G90/G91 (which also set the E mode, cancelling M82/M83),
// M82/M83, G92 shifts on any axis, G20/G21, the F word. Arcs (G2/G3, I/J or R, full circles,
// P turns, helices) become chords whose sagitta stays within gcode.arc_tolerance; the last
// chord ends exactly on the commanded end point. Positions are kept in the machine frame
// (G92 undone) and placed in the world by part.origin and part.yaw.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/job.hpp"
#include "mmprint/gcode/lexer.hpp"

namespace mmprint::gcode {

// One output item: a Move or an Action.
struct Item {
  enum class Type : std::uint8_t { move, action };
  Type type = Type::move;
  Move move;
  Action action;
};

struct Diagnostic {
  enum class Severity : std::uint8_t {
    note,     // accepted, no effect on this machine (G29 bed levelling, M115 ...)
    warning,  // the job goes on, but not exactly as written; --strict makes it an error
  };
  Severity severity = Severity::warning;
  SourceLocation where;
  std::string message;
  std::string key;  // the same for repeats of one kind (e.g. "M999"), for grouping
};

// What the slicer wrote about the job in its comments.
struct SlicerInfo {
  std::string generator;                 // "PrusaSlicer 2.5.0", "Cura_SteamEngine 4.13.0"
  std::optional<double> estimated_time;  // [s]
  std::optional<double> filament;        // [m] of filament
};

struct Options {
  bool strict = false;                                   // warnings are errors
  std::function<void(const Diagnostic&)> on_diagnostic;  // notes and warnings
};

// True for the commands the interpreter does not split into parameters: the ones it does not
// execute (unknown, or without effect on this machine) and those whose argument is text.
bool is_opaque(const Command& command);

class Interpreter {
 public:
  Interpreter(const Config& config, std::string file_name, Options options = {});

  // Interprets one lexed line. Items it makes are queued for next(). Throws InputError.
  void execute(const Block& block, std::uint64_t line);

  // The next queued item (a pointer valid until the next call), or nullptr when the queue
  // is empty.
  const Item* next();

  // End-of-input checks: an unclosed '%' program, a slicer file without its closing lines.
  // `last_line` is the number of the last line read.
  void finish(std::uint64_t last_line);

  // A warning about line `line` found outside the interpreter (an error with --strict).
  void warn_at(std::uint64_t line, std::uint32_t column, const std::string& message,
               const std::string& key);

  bool halted() const { return halted_; }  // after M112
  const SlicerInfo& slicer_info() const { return info_; }
  const MotionLimits& limits() const { return limits_; }
  bool program_ended() const { return percent_ == Percent::closed; }  // after the 2nd '%'

 private:
  enum class EMode : std::uint8_t { follow_xyz, absolute, relative };
  enum class Percent : std::uint8_t { none, open, closed };

  struct Arc {  // the chords of the arc being emitted
    bool active = false;
    double cx = 0, cy = 0;      // [mm] centre, native
    double a0 = 0, sweep = 0;   // [rad]
    double r0 = 0, r1 = 0;      // [mm] start and end radius (a spiral within tolerance)
    double z0 = 0, dz = 0;      // [mm]
    double end[3] = {0, 0, 0};  // [mm] exact end point, native
    double de = 0;              // [m] filament of the whole arc
    double e0 = 0;              // [m] cumulative filament at the start
    std::uint64_t n = 0, k = 0;
    std::uint64_t line = 0;
    double feed = 0;  // [m/s]
  };

  [[noreturn]] void fail(std::uint32_t column, const std::string& message) const;
  void warn(std::uint32_t column, const std::string& message, const std::string& key);
  void note(std::uint32_t column, const std::string& message, const std::string& key);

  void check_params(const Block& b, const Command& c, const char* allowed,
                    const char* flags_ok = "") const;
  double length_param(const Block& b, char letter) const;  // [mm] scaled, bounded
  double feed_param(const Block& b);                       // updates feed_, F present

  void command_g(const Block& b, const Command& c);
  void command_m(const Block& b, const Command& c);
  void command_t(const Block& b, const Command& c);
  void comment(std::string_view text);  // slicer metadata of the line being executed

  void not_executed(const Command& c);  // a note (no effect here) or a warning (unknown)
  // The XYZ end point (native mm) of a motion command, checked against the coordinate limit.
  void motion_target(const Block& b, double target[3]) const;
  double filament_change(const Block& b);  // [mm] the E change of a motion command
  // Refuses a move whose line is wider than print_head.max_extrude_cross_section, or that
  // pushes or pulls more than print_head.max_extrude_only_distance without moving X or Y
  // (Klipper's two checks). de: [mm] of filament; xy, path: [mm] moved in X-Y and in all.
  void check_extrusion(const Block& b, double de, double xy, double path) const;
  // The first extrusion with no hotend temperature set: warned, once.
  void check_hot(const Block& b, double de);
  void linear(const Block& b, const Command& c);
  void arc(const Block& b, const Command& c, bool clockwise);
  void home(const Block& b, const Command& c);
  void set_position(const Block& b, const Command& c);
  void firmware_retract(const Block& b, const Command& c, bool retract);
  void set_limits(const Block& b, const Command& c);

  // Adds a straight move from the current position to `target` (native mm) with filament
  // change de [m]; updates the position.
  void emit_move(const double target[3], double de, double feed, MoveSource source);
  Item& push(Item::Type type);
  Action& push_action(ActionKind kind);
  void emit_arc_chord();
  Eigen::Vector3d to_world(const double p[3]) const;
  bool e_relative() const;
  void emit_limits();

  // configuration
  Config config_;
  std::string file_;
  Options options_;
  double max_mm_ = 0;  // [mm] largest coordinate magnitude
  double cos_yaw_ = 1, sin_yaw_ = 0;

  // modal state (native machine frame, millimetres: the G-code boundary)
  double pos_[3] = {0, 0, 0};
  double shift_[3] = {0, 0, 0};  // logical = native + shift (G92)
  Eigen::Vector3d world_ = Eigen::Vector3d::Zero();
  double e_logical_ = 0;  // [mm] E as the file counts it
  double e_total_ = 0;    // [m] cumulative commanded filament
  double feed_ = 0;       // [mm/min]
  double scale_ = 1.0;    // [mm per unit]: 25.4 after G20
  bool rel_xyz_ = false;
  EMode e_mode_ = EMode::follow_xyz;
  double speed_factor_ = 1.0;  // M220
  double flow_ = 1.0;          // M221
  int tool_ = 0;
  bool retracted_ = false;       // G10 state
  double retracted_by_ = 0;      // [m]
  double lifted_by_ = 0;         // [mm]
  bool retracted_swap_ = false;  // the retraction was G10 S1
  double swap_extra_ = 0;        // [m] extra filament after a swap retraction (M208 W)
  MotionLimits limits_;
  bool halted_ = false;
  bool hotend_set_ = false;  // an M104/M109 set the hotend above 0 °C (and no S0 since)
  bool cold_warned_ = false;
  Percent percent_ = Percent::none;
  bool started_ = false;    // a line with words was executed (a '%' after it closes)
  std::uint64_t line_ = 0;  // the line being executed
  bool jerk_noted_ = false;

  // layers and slicer metadata
  bool layer_tags_ = false;
  bool layer_pending_ = false;
  int layer_index_ = -1;
  double last_extrude_z_ = -1e300;  // [mm] native, where the current layer started
  double cura_total_time_ = -1;     // [s]
  SlicerInfo info_;
  enum class Footer : std::uint8_t { none, prusa, cura, slic3r } footer_ = Footer::none;
  bool footer_seen_ = false;

  // output queue
  static constexpr int kQueue = 16;
  Item queue_[kQueue];
  int head_ = 0, count_ = 0;
  Arc arc_;
};

}  // namespace mmprint::gcode
