// The dry run: a plan's periods against a recording device — each period's planned nozzle,
// q_d, η_d and the MD25 bytes for them (open loop: each byte carries the last one's rounding)
// written as a row of the trajectory CSV — with the figures of its summary.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <set>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/plan.hpp"
#include "mmprint/runtime/trajectory_csv.hpp"

namespace mmprint::runtime {

struct DryRunReport {
  double duration = 0;  // [s] of the planned motion
  std::uint64_t rows = 0;
  double peak[5] = {0, 0, 0, 0, 0};  // [1] largest |η_i| / limit
  std::uint64_t peak_line[5] = {0, 0, 0, 0, 0};
  double max_tracking = 0;  // [m] largest |FK(q) − x_d|
  std::uint64_t max_tracking_line = 0;
  std::uint64_t degraded = 0, failed = 0, beta_clamped = 0;
  std::set<std::uint64_t> degraded_lines;  // the first few
  double e_pushed = 0, e_last = 0;         // [m] filament
  bool interrupted = false;                // the CSV is not complete
  static constexpr std::size_t kLinesKept = 8;

  // Each |η_i| against its limit, keeping the largest and its line.
  void record_peaks(const QuasiVelocity& eta, std::uint64_t line, const double (&limit)[5]);
};

// Runs the plan to its end (or until `interrupted` says so), one row per period into `csv`
// (not committed: the caller commits the file when it wants it). Throws InputError on bad
// input, Error on a write error. `progress` (may be empty) is called with the plan's bytes
// read every few thousand rows.
DryRunReport dry_run(Plan& plan, TrajectoryCsv& csv, const Config& config,
                     const std::function<bool()>& interrupted = nullptr,
                     const std::function<void(std::uint64_t)>& progress = nullptr);

}  // namespace mmprint::runtime
