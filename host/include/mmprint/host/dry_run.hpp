// The dry run without its command line: a G-code reader in, the trajectory CSV out, and the
// figures of the summary (also what the benchmark drives).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <set>

#include "mmprint/core/config.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/progress.hpp"
#include "mmprint/host/trajectory_csv.hpp"
#include "mmprint/planner/trajectory.hpp"

namespace mmprint::host {

struct DryRunReport {
  double duration = 0;  // [s] of the planned motion
  std::uint64_t rows = 0, lines = 0;
  double peak[5] = {0, 0, 0, 0, 0};  // [1] largest |η_i| / limit
  std::uint64_t peak_line[5] = {0, 0, 0, 0, 0};
  double max_tracking = 0;  // [m] largest |FK(q) − x_d|
  std::uint64_t max_tracking_line = 0;
  std::uint64_t degraded = 0, failed = 0, beta_clamped = 0;
  std::set<std::uint64_t> degraded_lines;  // the first few
  double e_pushed = 0, e_last = 0;         // [m] filament
  planner::PlannerStats planner;
  planner::JointCaps caps;
  bool interrupted = false;  // by SIGINT/SIGTERM: the CSV is not complete
  static constexpr std::size_t kLinesKept = 8;

  // Each |η_i| against its limit, keeping the largest and its line.
  void record_peaks(const Eigen::Matrix<double, 5, 1>& eta, std::uint64_t line,
                    const double (&limit)[5]) {
    for (int i = 0; i < 5; ++i) {
      const double u = std::abs(eta[i]) / limit[i];
      if (u > peak[i]) {
        peak[i] = u;
        peak_line[i] = line;
      }
    }
  }
};

// Reads the job to its end, writing one row per control period (not committed: the caller
// commits the CSV when it wants the file). Throws InputError on bad G-code, Error on a write
// error.
DryRunReport plan_to_csv(gcode::Reader& reader, TrajectoryCsv& csv, const Config& config,
                         Progress* progress = nullptr);

}  // namespace mmprint::host
