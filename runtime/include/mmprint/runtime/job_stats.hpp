// What `mmprint check` reports about a job: counts, distances, filament, extents, layers and
// a first print-time estimate, accumulated item by item in constant memory.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "mmprint/core/job.hpp"

namespace mmprint::runtime {

// A first print-time estimate without lookahead: each move is a trapezoid between junction
// speeds from the junction-deviation model (Marlin/Klipper), each limited to what the
// neighbouring move can reach. Also two bounds: every move at its programmed feed (capped
// by the limits), and every move starting and ending at rest.
class TimeEstimate {
 public:
  void add(const Move& move, const MotionLimits& limits);
  void add(const Move& move, double length, const MotionLimits& limits);  // length [m] known
  void add_dwell(double seconds) { dwell_ += seconds; }
  void finish();  // ends the last move at rest

  double estimate() const { return estimate_ + dwell_; }  // [s]
  double lower() const { return lower_ + dwell_; }        // [s]
  double upper() const { return upper_ + dwell_; }        // [s]

 private:
  // Speeds are kept squared where only comparisons need them: fewer square roots.
  struct Piece {
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();  // unit direction (zero for E-only)
    double length = 0;  // [m] of the nozzle path, or of filament for E-only moves
    double v = 0;       // [m/s] cruise speed
    double a = 0;       // [m/s²]
    double entry2 = 0;  // [m²/s²] entry speed squared
    bool nozzle = false;
  };
  void close(double exit2);

  std::optional<Piece> pending_;
  double jd_ = 0;
  double estimate_ = 0, lower_ = 0, upper_ = 0, dwell_ = 0;
};

struct JobStats {
  std::array<std::uint64_t, 4> moves_by_kind{};  // indexed by MoveKind
  std::uint64_t arc_chords = 0;
  double extrude_distance = 0;    // [m]
  double travel_distance = 0;     // [m] (including retractions with motion)
  double filament_pushed = 0;     // [m] sum of positive E changes
  double filament_retracted = 0;  // [m] sum of negative E changes, positive
  double filament_net = 0;        // [m] cumulative E at the end
  Eigen::Vector3d box_min = Eigen::Vector3d::Constant(1e300);   // [m] world, of extrusion
  Eigen::Vector3d box_max = Eigen::Vector3d::Constant(-1e300);  // [m]
  int layers_tagged = 0;                                        // layer changes from slicer tags
  int layers_inferred = 0;  // layer changes found from the extrusion heights
  std::optional<double> hotend_target, bed_target;  // [°C] the highest set
  bool emergency_stop = false;
  std::uint64_t emergency_line = 0;
  TimeEstimate time;
  MotionLimits limits;

  std::uint64_t moves() const;
  // The slicer's layer count where it tags layers, else the count from the extrusion heights.
  int layers() const { return layers_tagged > 0 ? layers_tagged : layers_inferred; }
  bool has_extrusion() const { return box_min.x() <= box_max.x(); }
  void add(const Move& move);
  void add(const Action& action);

 private:
  bool extruding_ = false;  // the last move extruded (its end is in the box already)
};

}  // namespace mmprint::runtime
