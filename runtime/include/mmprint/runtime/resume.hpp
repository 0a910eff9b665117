// Where a stopped print was, so that it can go on: `mmprint print FILE` leaves FILE.resume when
// it stops early (Ctrl-C, a fault), and `print FILE --resume [STATE]` continues from that point
// of the file — the nozzle lifted, brought over it, lowered, the filament primed — or
// `--from-line N` from the start of line N's first move. The state is a small YAML file:
//
//   # mmprint resume state: `mmprint print FILE --resume` goes on from here
//   file: part.gcode
//   line: 1234        # the G-code line under way
//   layer: 12
//   nozzle: [12.5, -270.25, 2.3]   # [mm] world: the planned nozzle where it stopped
//   e: 512.301        # [mm] of filament: the file's cumulative count there
//
// The plan of a resumed job (GcodePlan::resume_from): every line before the point is read as
// the machine would (positions, E, units, temperatures) but not moved; then, from where the
// robot stands, the nozzle up to `lift` above the point, across, down, `prime` of filament
// pushed, and the rest of the line under way from the point, then the file's lines on.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace mmprint::runtime {

struct ResumePoint {
  std::uint64_t line = 0;  // 1-based; the line under way
  bool exact = true;       // false: the start of `line`'s first move (--from-line)
  Eigen::Vector3d nozzle = Eigen::Vector3d::Zero();  // [m] world (exact only)
  double e = 0;                                      // [m] cumulative filament (exact only)
  int layer = 0;
};

// FILE.resume, beside the G-code file.
std::string resume_path(const std::string& gcode);
// Written whole or not at all (AtomicFile); throws Error when it cannot be.
void write_resume(const std::string& path, const std::string& gcode, const ResumePoint& point);
// Throws InputError naming the state file's place for anything missing or malformed, and
// when the state is of another G-code file than `gcode` (compared by name).
ResumePoint read_resume(const std::string& path, const std::string& gcode);

}  // namespace mmprint::runtime
