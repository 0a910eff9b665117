// mmprint dry-run: plan a sliced part into the whole robot's trajectory, one CSV row per
// control period, without moving anything; then say what the robot would do.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "mmprint/control/feedforward.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/host/dry_run.hpp"
#include "mmprint/host/joint_plan.hpp"
#include "mmprint/kinematics/robot_model.hpp"
#include "mmprint/host/diagnostics.hpp"
#include "mmprint/host/progress.hpp"
#include "mmprint/host/text.hpp"
#include "mmprint/host/trajectory_csv.hpp"
#include "mmprint/planner/trajectory.hpp"

namespace mmprint::host {

namespace {

using kinematics::IkStatus;

constexpr const char* kEtaNames[5] = {"v", "omega", "rot_dot", "z_dot", "r_dot"};

std::string lines_list(const std::set<std::uint64_t>& lines, std::uint64_t total) {
  std::string s;
  for (const auto l : lines) s += fmt::format("{}{}", s.empty() ? "" : ", ", l);
  if (total > lines.size()) s += ", …";
  return s;
}

// "v 28% (line 33), omega 20% (line 0), … of each limit"
std::string peaks_text(const DryRunReport& f) {
  std::string s;
  for (int i = 0; i < 5; ++i)
    s += fmt::format("{}{} {:.0f}% (line {})", i ? ", " : "", kEtaNames[i], 100 * f.peak[i],
                     f.peak_line[i]);
  return s + " of each limit";
}

void print_summary(const std::string& name, const std::string& out, const Config& c,
                   const DryRunReport& f, const TrajectoryCsv& csv) {
  const planner::PlannerStats& s = f.planner;
  const double duration = f.duration;
  fmt::print("{} → {}\n", name, out);
  const auto row = [](const char* key, const std::string& value) {
    fmt::print("  {:<15} {}\n", key, value);
  };
  row("duration", fmt::format("{} ({} rows at {:g} Hz)", format_duration(duration),
                              format_count(csv.rows()), c.control.rate_hz));
  row("distance", fmt::format("{:.3f} m of nozzle path in {} moves", s.distance,
                              format_count(s.moves)));
  row("filament", fmt::format("{:.3f} mm net, {:.3f} mm pushed", units::m_to_mm(f.e_last),
                              units::m_to_mm(f.e_pushed)));
  if (s.barriers > 0 || s.dwell > 0)
    row("stops", fmt::format("{} (waits, dwells, syncs), {} dwelling", format_count(s.barriers),
                             format_duration(s.dwell)));
  row("peak speed", peaks_text(f));
  const planner::JointCaps& k = f.caps;
  if (s.slowed == 0) {
    row("slowed", "no move: the feeds are within what the joints allow");
  } else {
    std::string by;
    for (int i = 1; i < 4; ++i)
      if (s.slowed_by[i])
        by += fmt::format("{}{} by {}", by.empty() ? "" : ", ", format_count(s.slowed_by[i]),
                          planner::to_string(static_cast<planner::CapSource>(i)));
    row("slowed", fmt::format("{} of {} moves by the joints' limits ({}); the joints allow the "
                              "nozzle {:.1f} mm/s across, {:.1f} mm/s up and down",
                              format_count(s.slowed), format_count(s.moves), by,
                              units::m_to_mm(k.v_xy), units::m_to_mm(k.v_z)));
    auto worst = s.worst;
    std::sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) {
      const double ra = a.v_max / a.v_cartesian, rb = b.v_max / b.v_cartesian;
      return ra != rb ? ra < rb : a.line < b.line;  // the most slowed first, then by line
    });
    for (const auto& w : worst)
      fmt::print("    line {}: {:.1f} → {:.1f} mm/s ({:.0f}% of the feed, {})\n", w.line,
                 units::m_to_mm(w.v_cartesian), units::m_to_mm(w.v_max),
                 100 * w.v_max / w.v_cartesian, planner::to_string(w.by));
  }
  row("tracking", fmt::format("max {:.4f} mm between the planned nozzle and FK(q) (line {})",
                              units::m_to_mm(f.max_tracking), f.max_tracking_line));
  if (f.degraded == 0 && f.failed == 0) {
    row("IK", "every step exact (no limit saturated, no damping)");
  } else {
    row("IK", fmt::format("{} degraded steps (a limit saturated or damped near a singularity), "
                          "{} failed; lines {}",
                          format_count(f.degraded), format_count(f.failed),
                          lines_list(f.degraded_lines, f.degraded + f.failed)));
  }
  if (f.beta_clamped > 0)
    row("beta", fmt::format("{} bytes clamped to 0..255", format_count(f.beta_clamped)));
}

}  // namespace

DryRunReport plan_to_csv(gcode::Reader& reader, TrajectoryCsv& csv, const Config& config,
                         Progress* progress) {
  DryRunReport f;
  control::Feedforward robot(config);
  planner::Planner planner(config);
  planner.set_start(robot.nozzle());
  planner::Sampler sampler(config.control.rate_hz);
  sampler.set_start(robot.nozzle());
  const QuasiLimits& v = config.limits.velocity;
  const double limit[5] = {v.v, v.omega, v.rot_dot, v.z_dot, v.r_dot};

  TrajectoryRow row;
  planner::Sample now, next;
  bool have_now = false;
  const auto emit = [&](const planner::Sample& a, const planner::Sample& b) {
    const control::FeedforwardStep& st = robot.step(a.position, b.position);
    row.t = a.t;
    row.line = a.line;
    row.x_d = a.position;
    row.x = st.nozzle;
    row.q = st.q;
    row.eta = st.eta;
    row.beta = st.beta;
    row.e_mm = units::m_to_mm(a.e);
    csv.add(row);
    f.record_peaks(st.eta, a.line, limit);
    const double err = st.ik.error;  // |x_d − FK(q)|, from the IK
    if (err > f.max_tracking) {
      f.max_tracking = err;
      f.max_tracking_line = a.line;
    }
    if (st.ik.status != IkStatus::ok) {
      (st.ik.status == IkStatus::failed ? f.failed : f.degraded) += 1;
      if (f.degraded_lines.size() < DryRunReport::kLinesKept) f.degraded_lines.insert(a.line);
    }
    f.beta_clamped += static_cast<std::uint64_t>(st.beta_clamped);
    if (a.e > f.e_last) f.e_pushed += a.e - f.e_last;
    f.e_last = a.e;
  };
  const auto run_samples = [&] {
    planner::Segment seg;
    while (planner.pop(seg)) sampler.push(seg);
    while (sampler.next(next)) {
      if (have_now) emit(now, next);
      now = next;
      have_now = true;
    }
  };

  // The nozzle's vertical reach: the vertical leadscrew alone sets its height (z = z_q +
  // hplat − ee). A move beyond it cannot be printed by any motion of the robot: refused at
  // its line, before anything is written for it.
  const double z_low = config.limits.z_q[0] + config.geometry.hplat - config.geometry.ee;
  const double z_high = config.limits.z_q[1] + config.geometry.hplat - config.geometry.ee;
  while (const gcode::Item* item = reader.next()) {
    if (item->type == gcode::Item::Type::move) {
      const Move& m = item->move;
      if (m.end.z() < z_low - 1e-9 || m.end.z() > z_high + 1e-9)
        throw InputError({reader.name(), m.line, 1},
                         fmt::format("the nozzle cannot reach z = {:.3f} mm (world): the "
                                     "vertical leadscrew gives {:.3f} … {:.3f} mm (limits.z_q, "
                                     "geometry.hplat − geometry.ee, part.origin)",
                                     units::m_to_mm(m.end.z()), units::m_to_mm(z_low),
                                     units::m_to_mm(z_high)));
      planner.add(m);
    } else {
      planner.add(item->action);
    }
    run_samples();
    if (progress) progress->update(reader.bytes_read());
    if (interrupted()) {
      f.interrupted = true;
      return f;
    }
  }
  planner.finish();
  sampler.finish();
  run_samples();
  if (have_now) emit(now, now);  // the last row: standing at the end
  f.duration = now.t;
  f.rows = csv.rows();
  f.lines = reader.lines();
  f.planner = planner.stats();
  f.caps = planner.joint_caps();
  return f;
}

DryRunReport plan_joints_to_csv(planner::JointTrajectory& traj, TrajectoryCsv& csv,
                                const Config& config) {
  DryRunReport f;
  const kinematics::RobotModel model(config.geometry);
  const control::MotorModel motors(config);
  const QuasiLimits& v = config.limits.velocity;
  const double limit[5] = {v.v, v.omega, v.rot_dot, v.z_dot, v.r_dot};
  const double T = 1 / config.control.rate_hz;
  TrajectoryRow row;
  planner::JointSample s;
  Eigen::Matrix<double, 5, 1> eta_before = Eigen::Matrix<double, 5, 1>::Zero();
  while (traj.next(s)) {
    row.t = s.t;
    row.line = s.line;
    row.q = s.q;
    row.x_d = row.x = model.nozzle(s.q);  // planned in joint space: the nozzle is where q puts it
    row.eta = s.eta;
    int clamped = 0;
    row.beta = motors.betas_for_motion(s.q, s.eta, eta_before, T, &clamped);
    eta_before = s.eta;
    f.beta_clamped += static_cast<std::uint64_t>(clamped);
    csv.add(row);
    f.record_peaks(s.eta, s.line, limit);
    if (interrupted()) {
      f.interrupted = true;
      return f;
    }
  }
  f.duration = s.t;
  f.rows = csv.rows();
  return f;
}

int run_dry_run(const DryRunOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  Config& config = *loaded;
  if (o.rate_hz) {
    if (!(*o.rate_hz >= 1 && *o.rate_hz <= 10000)) {
      fmt::print(stderr, "mmprint dry-run: error: --rate {:g}: must be within 1 … 10000 Hz (it "
                         "stands for control.rate_hz)\n",
                 *o.rate_hz);
      return kExitUsage;
    }
    config.control.rate_hz = *o.rate_hz;
  }
  DiagnosticLog log;
  gcode::Options options;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };

  try {
    if (is_joint_plan_file(o.file)) {
      planner::JointTrajectory traj = load_joint_plan(o.file, config);
      TrajectoryCsv csv(o.output);
      const DryRunReport r = plan_joints_to_csv(traj, csv, config);
      if (r.interrupted) {
        fmt::print(stderr, "{}: interrupted; no output written\n", o.file);
        return kExitInterrupted;
      }
      csv.commit();
      fmt::print("{} → {}\n", o.file, o.output);
      fmt::print("  {:<15} {} ({} rows at {:g} Hz), {} joint-space pieces on cubic laws\n",
                 "duration", format_duration(r.duration), format_count(r.rows),
                 config.control.rate_hz, traj.pieces().size());
      fmt::print("  {:<15} {}\n", "peak speed", peaks_text(r));
      return kExitOk;
    }
    gcode::Reader reader(gcode::open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config,
                         options);
    TrajectoryCsv csv(o.output);
    Progress progress("dry-run", reader.size(), !o.quiet && stderr_is_terminal());
    const DryRunReport r = plan_to_csv(reader, csv, config, &progress);
    progress.clear();
    if (r.interrupted) {
      fmt::print(stderr, "{}: interrupted at line {}; no output written\n", reader.name(),
                 reader.lines());
      return kExitInterrupted;
    }
    csv.commit();
    print_summary(reader.name(), o.output, config, r, csv);
    for (const std::string& w : log.warning_lines()) fmt::print(stderr, "{}\n", w);
  } catch (const Error& e) {  // bad input, or the output cannot be written
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace mmprint::host
