// mmprint dry-run: plan a sliced part (or a joint-space plan) into the whole robot's
// trajectory, one CSV row per control period, without moving anything; then say what the
// robot would do.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "console.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/progress.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/runtime/diagnostics.hpp"
#include "mmprint/runtime/dry_run.hpp"
#include "mmprint/runtime/job_bounds.hpp"
#include "mmprint/runtime/joint_plan.hpp"

namespace mmprint::host {

namespace {

constexpr const char* kEtaNames[5] = {"v", "omega", "rot_dot", "z_dot", "r_dot"};

std::string lines_list(const std::set<std::uint64_t>& lines, std::uint64_t total) {
  std::string s;
  for (const auto l : lines) s += fmt::format("{}{}", s.empty() ? "" : ", ", l);
  if (total > lines.size()) s += ", …";
  return s;
}

// "v 28% (line 33), omega 20% (line 0), … of each limit"
std::string peaks_text(const runtime::DryRunReport& f) {
  std::string s;
  for (int i = 0; i < 5; ++i)
    s += fmt::format("{}{} {:.0f}% (line {})", i ? ", " : "", kEtaNames[i], 100 * f.peak[i],
                     f.peak_line[i]);
  return s + " of each limit";
}

void print_summary(const std::string& name, const std::string& out, const Config& c,
                   const runtime::DryRunReport& f, const runtime::GcodePlan& plan) {
  const planner::PlannerStats& s = plan.planner_stats();
  const double duration = f.duration;
  fmt::print("{} → {}\n", name, out);
  const auto row = [](const char* key, const std::string& value) {
    fmt::print("  {:<15} {}\n", key, value);
  };
  row("duration", fmt::format("{} ({} rows at {:g} Hz)", format_duration(duration),
                              format_count(f.rows), c.control.rate_hz));
  row("distance",
      fmt::format("{:.3f} m of nozzle path in {} moves", s.distance, format_count(s.moves)));
  row("filament", fmt::format("{:.3f} mm net, {:.3f} mm pushed", units::m_to_mm(f.e_last),
                              units::m_to_mm(f.e_pushed)));
  if (s.barriers > 0 || s.dwell > 0)
    row("stops", fmt::format("{} (waits, dwells, syncs), {} dwelling", format_count(s.barriers),
                             format_duration(s.dwell)));
  row("peak speed", peaks_text(f));
  const planner::JointCaps& k = plan.joint_caps();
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

int run_dry_run(const DryRunOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  Config& config = *loaded;
  if (o.rate_hz) {
    if (!(*o.rate_hz >= 1 && *o.rate_hz <= 10000)) {
      fmt::print(stderr,
                 "mmprint dry-run: error: --rate {:g}: must be within 1 … 10000 Hz (it "
                 "stands for control.rate_hz)\n",
                 *o.rate_hz);
      return kExitUsage;
    }
    config.control.rate_hz = *o.rate_hz;
  }
  runtime::DiagnosticLog log;
  gcode::Options options;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };
  const auto stop = [] { return interrupted(); };
  try {
    if (runtime::is_joint_plan_file(o.file)) {
      runtime::JointPlan plan(runtime::load_joint_plan(o.file, config), config);
      runtime::TrajectoryCsv csv(o.output, {o.file, o.config});
      const runtime::DryRunReport r = runtime::dry_run(plan, csv, config, stop);
      if (r.interrupted) {
        fmt::print(stderr, "{}: interrupted; no output written\n", o.file);
        return kExitInterrupted;
      }
      csv.commit();
      fmt::print("{} → {}\n", o.file, o.output);
      fmt::print("  {:<15} {} ({} rows at {:g} Hz), {} joint-space pieces on cubic laws\n",
                 "duration", format_duration(r.duration), format_count(r.rows),
                 config.control.rate_hz, plan.trajectory().pieces().size());
      fmt::print("  {:<15} {}\n", "peak speed", peaks_text(r));
      return kExitOk;
    }
    // The job's length and its CSV's size before a byte is written (a file; standard input is
    // bounded as it runs).
    runtime::size_job(o.file, config, o.output);
    gcode::Reader reader(open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config, options);
    runtime::GcodePlan plan(reader, config);
    runtime::TrajectoryCsv csv(o.output, {o.file, o.config});
    Progress progress("dry-run", reader.size(), !o.quiet && stderr_is_terminal());
    const runtime::DryRunReport r = runtime::dry_run(
        plan, csv, config, stop, [&](std::uint64_t bytes) { progress.update_now(bytes); });
    progress.clear();
    if (r.interrupted) {
      fmt::print(stderr, "{}: interrupted at line {}; no output written\n", reader.name(),
                 reader.lines());
      return kExitInterrupted;
    }
    csv.commit();
    print_summary(reader.name(), o.output, config, r, plan);
    for (const std::string& w : log.warning_lines()) fmt::print(stderr, "{}\n", w);
  } catch (const Error& e) {  // bad input, or the output cannot be written
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace mmprint::host
