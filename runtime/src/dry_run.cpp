#include "mmprint/runtime/dry_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <system_error>

#include "mmprint/core/error.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/drivers/md25_interface.hpp"
#include "mmprint/runtime/job_bounds.hpp"

namespace mmprint::runtime {

void DryRunReport::record_peaks(const QuasiVelocity& eta, std::uint64_t line,
                                const double (&limit)[5]) {
  for (int i = 0; i < 5; ++i) {
    const double u = std::abs(eta[i]) / limit[i];
    if (u > peak[i]) {
      peak[i] = u;
      peak_line[static_cast<std::size_t>(i)] = line;
    }
  }
}

DryRunReport dry_run(Plan& plan, TrajectoryCsv& csv, const Config& config,
                     const std::function<bool()>& interrupted,
                     const std::function<void(std::uint64_t)>& progress) {
  constexpr std::uint64_t kPollRows = 4096;  // rows between looks at the operator and progress
  DryRunReport f;
  drivers::Md25Interface md25(config, drivers::Md25Interface::Rounding::carried);
  const QuasiLimits& v = config.limits.velocity;
  const double limit[5] = {v.v, v.omega, v.rot_dot, v.z_dot, v.r_dot};
  // The disk the CSV goes to: a run that would leave less than kReserve free stops there, at
  // its line, instead of filling it (the job's own bound is gcode.max_job_duration).
  constexpr std::uint64_t kReserve = kDiskReserve;
  std::error_code ec;
  const std::filesystem::space_info disk =
      std::filesystem::space(std::filesystem::absolute(csv.path(), ec).parent_path(), ec);
  const std::uint64_t room = ec || disk.available < kReserve ? 0 : disk.available - kReserve;
  PlanPoint p;
  TrajectoryRow row;
  while (plan.next(p)) {
    row.t = p.t;
    row.line = p.line;
    row.x_d = p.nozzle;
    row.x = p.nozzle_fk;
    row.q = p.q;
    row.eta = p.command.eta;
    row.beta = md25.command(p.command).beta;
    row.e_mm = units::m_to_mm(p.e);
    csv.add(row);
    f.record_peaks(p.command.eta, p.line, limit);
    if (p.ik_error > f.max_tracking) {
      f.max_tracking = p.ik_error;
      f.max_tracking_line = p.line;
    }
    if (p.ik != kinematics::IkStatus::ok) {
      (p.ik == kinematics::IkStatus::failed ? f.failed : f.degraded) += 1;
      if (f.degraded_lines.size() < DryRunReport::kLinesKept) f.degraded_lines.insert(p.line);
    }
    f.beta_clamped += static_cast<std::uint64_t>(md25.clamped());
    if (p.e > f.e_last) f.e_pushed += p.e - f.e_last;
    f.e_last = p.e;
    f.duration = p.t;
    if (csv.rows() % kPollRows == 0) {
      if (!ec && csv.bytes() > room)
        throw Error(fmt::format(
            "{}: error: the CSV has reached {} at line {} and would leave less than {} free on "
            "its disk ({} were free at the start)",
            csv.path(), format_bytes(csv.bytes()), p.line, format_bytes(kReserve),
            format_bytes(disk.available)));
      if (progress) progress(plan.bytes_read());
      if (interrupted && interrupted()) {
        f.interrupted = true;
        break;
      }
    }
  }
  f.rows = csv.rows();
  return f;
}

}  // namespace mmprint::runtime
