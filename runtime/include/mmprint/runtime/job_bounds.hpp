// A job's size before it runs: a G-code file read through the interpreter and the planner
// alone (no sampling, no kinematics: a few per cent of a dry run's time), so that a job that
// would run for weeks or fill the disk is refused before a byte is written or a motor moves.
#pragma once

#include <cstdint>
#include <string>

#include "mmprint/core/config.hpp"

namespace mmprint::runtime {

struct JobSize {
  bool known = false;      // false for standard input or a pipe (read once only)
  double duration = 0;     // [s] planned as dry-run plans it
  std::uint64_t rows = 0;  // control periods: the trajectory CSV's rows
};

// The most a trajectory CSV row takes: 190 … 230 bytes in the bundled and shared parts
// (cube20: 200 B); beyond it the estimate of a CSV's size errs on the large side.
inline constexpr std::uint64_t kTrajectoryRowBytes = 256;
// What a run leaves free on its output's disk at the least.
inline constexpr std::uint64_t kDiskReserve = 64ull << 20;

// The message for a job planned past gcode.max_job_duration (`most`), at the line it reaches it.
std::string job_too_long(double reached, double most);

// Sizes the job in `file` (a G-code file; "-" or a pipe: nothing known, nothing checked — the
// runs' own bounds apply as they go). Throws InputError at the line where the planned job
// passes gcode.max_job_duration, or for a line the file cannot be read at (nothing has run);
// given `output`, mmprint::Error when the trajectory CSV would leave less than kDiskReserve free
// on the output's disk.
JobSize size_job(const std::string& file, const Config& config, const std::string& output = {});

}  // namespace mmprint::runtime
