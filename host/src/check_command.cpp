// mmprint check: read a G-code file as the machine would, report what it would do.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "console.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/progress.hpp"
#include "mmprint/core/stop.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/runtime/diagnostics.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "mmprint/runtime/job_bounds.hpp"
#include "mmprint/runtime/job_stats.hpp"
#include "mmprint/runtime/moves_csv.hpp"
#include "mmprint/runtime/plan_review.hpp"

namespace mmprint::host {

namespace {

std::string mm(double metres) { return fmt::format("{:.3f}", units::m_to_mm(metres)); }

void print_report(const gcode::Reader& reader, const runtime::JobStats& s, const runtime::DiagnosticLog& log,
                  bool halted, double planned, const runtime::ReviewReport& review) {
  const gcode::SlicerInfo& info = reader.interpreter().slicer_info();
  std::string title = reader.name();
  if (!info.generator.empty()) title += " — " + info.generator;
  fmt::print("{}\n", title);
  const auto row = [](const char* key, const std::string& value) {
    fmt::print("  {:<15} {}\n", key, value);
  };
  row("lines", format_count(reader.lines()));
  const auto& k = s.moves_by_kind;
  row("moves",
      fmt::format("{}: {} extrude, {} travel, {} retract, {} unretract{}", format_count(s.moves()),
                  format_count(k[1]), format_count(k[0]), format_count(k[2]), format_count(k[3]),
                  s.arc_chords ? fmt::format(" ({} of them arc chords)", format_count(s.arc_chords))
                               : std::string()));
  std::string filament = fmt::format("{} mm net ({} pushed, {} retracted)", mm(s.filament_net),
                                     mm(s.filament_pushed), mm(s.filament_retracted));
  if (info.filament) filament += fmt::format("; the slicer says {} mm", mm(*info.filament));
  row("filament", filament);
  row("distance",
      fmt::format("{:.3f} m: {:.3f} m extruding, {:.3f} m travel",
                  s.extrude_distance + s.travel_distance, s.extrude_distance, s.travel_distance));
  if (s.has_extrusion()) {
    const Eigen::Vector3d size = s.box_max - s.box_min;
    row("extrusion box", fmt::format("X {} … {}  Y {} … {}  Z {} … {} mm (world)",
                                     mm(s.box_min.x()), mm(s.box_max.x()), mm(s.box_min.y()),
                                     mm(s.box_max.y()), mm(s.box_min.z()), mm(s.box_max.z())));
    row("size", fmt::format("{} × {} × {} mm", mm(size.x()), mm(size.y()), mm(size.z())));
  } else {
    row("extrusion box", "none: the file extrudes nothing");
  }
  row("layers", fmt::format("{} (from the {})", s.layers(),
                            s.layers_tagged > 0 ? "slicer's layer tags" : "extrusion heights"));
  std::string time = fmt::format(
      "{} on this robot (planned as dry-run plans it: S-curves, the joints' limits, stops at "
      "waits)",
      format_duration(planned));
  row("print time", time);
  std::string cartesian = fmt::format(
      "≈ {} for a Cartesian printer with these limits (from {} at the programmed feeds to {} "
      "stopping after every move)",
      format_duration(s.time.estimate()), format_duration(s.time.lower()),
      format_duration(s.time.upper()));
  if (info.estimated_time)
    cartesian += fmt::format("; the slicer says {}", format_duration(*info.estimated_time));
  row("", cartesian);
  for (const auto& [key, text] : review.rows) row(key.c_str(), text);
  std::string heat;
  if (s.hotend_target) heat += fmt::format("hotend {:g} °C", *s.hotend_target);
  if (s.bed_target) heat += fmt::format("{}bed {:g} °C", heat.empty() ? "" : ", ", *s.bed_target);
  row("heaters", heat.empty() ? std::string("not set") : heat);
  if (halted)
    row("stopped", fmt::format("by M112 (emergency stop) at line {}: nothing after it runs",
                               s.emergency_line));
  const std::string notes = log.notes_summary();
  if (!notes.empty()) row("skipped", notes + ": no effect on this machine");
  if (log.warnings() == 0) {
    row("warnings", "none");
  } else {
    row("warnings", format_count(log.warnings()));
    for (const std::string& w : log.warning_lines()) fmt::print("    {}\n", w);
  }
}

}  // namespace

std::optional<Config> command_config(const std::string& file) {
  try {
    return file.empty() ? default_config() : load_config(file);
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return std::nullopt;
  }
}

int run_check(const CheckOptions& o, const runtime::Cameras& cameras) {
  const std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  std::error_code ec;  // a pipe is read once: the plan's review reads the file a second time
  const bool reread = o.file != "-" && std::filesystem::is_regular_file(o.file, ec);
  const bool vision = reread && !o.no_review && config.vision.enabled && !o.no_vision;
  if (vision && !cameras.in_view) return run_with_cameras();  // mmprint-vision has the map
  runtime::DiagnosticLog log;
  gcode::Options options;
  options.strict = o.strict;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };

  runtime::JobStats stats;
  try {
    std::unique_ptr<runtime::MovesCsv> csv;
    gcode::Reader reader(open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config, options);
    if (!o.moves_csv.empty())
      csv = std::make_unique<runtime::MovesCsv>(o.moves_csv,
                                                std::vector<std::string>{o.file, o.config});
    const auto size = reader.size();  // read twice (a second time for the plan's review)
    Progress progress("check", size && o.file != "-" ? std::optional(2 * *size) : size,
                      !o.quiet && stderr_is_terminal());
    // The print time as the dry-run would plan it: the sum of the timeline's segments.
    planner::Planner planner(config);
    double planned = 0;
    bool too_long = false;  // past gcode.max_job_duration: dry-run and print refuse it there
    const auto time_segments = [&] {
      planner::Segment seg;
      while (planner.pop(seg)) {
        planned += seg.duration;
        if (too_long || planned <= config.gcode.max_job_duration) continue;
        too_long = true;
        const std::string why = runtime::job_too_long(planned, config.gcode.max_job_duration) +
                                "; dry-run and print refuse it";
        if (o.strict) throw InputError({reader.name(), seg.line, 1}, why);
        gcode::Diagnostic d;
        d.where = {reader.name(), seg.line, 1};
        d.message = why;
        d.key = "job too long";
        log.add(d);
      }
    };
    while (const gcode::Item* item = reader.next()) {
      if (item->type == gcode::Item::Type::move) {
        stats.add(item->move);
        planner.add(item->move);
        if (csv) csv->add(item->move);
      } else {
        stats.add(item->action);
        planner.add(item->action);
      }
      time_segments();
      progress.update(reader.bytes_read());
      if (interrupted()) {
        progress.clear();
        fmt::print(stderr, "{}: interrupted at line {}; no output written\n", reader.name(),
                   reader.lines());
        return kExitInterrupted;
      }
    }
    stats.time.finish();
    planner.finish();
    time_segments();
    runtime::ReviewReport review;  // the plan's periods, as dry-run makes them: a second reading
    if (!o.no_review && (!reread || too_long)) {
      review.rows.emplace_back("plan", too_long ? "not reviewed: the job is too long"
                                                : "not reviewed: a pipe is read once (name a file "
                                                  "to have the platform's motion reviewed)");
    } else if (!o.no_review) {
      const auto shown = [&](std::uint64_t b) {
        if (interrupted()) throw Stopped();  // Ctrl-C: no report
        progress.update_now(reader.bytes_read() + b, "the plan");
      };
      const auto plan =
          runtime::review_job(o.file, config, vision ? cameras.in_view(config) : nullptr, shown);
      review = runtime::report(plan, reader.name(), config);
    }
    for (const gcode::Diagnostic& w : review.warnings) {
      if (o.strict) throw InputError(w.where, w.message);
      log.add(w);
    }
    progress.clear();
    if (csv) csv->commit();
    print_report(reader, stats, log, reader.halted(), planned, review);
  } catch (const Error& e) {  // bad input, or the output cannot be written
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  return kExitOk;
}

int run_config_show(const std::string& file, ConfigView view) {
  try {
    const Config c = file.empty() ? default_config() : load_config(file);
    fmt::print("{}",
               view == ConfigView::yaml ? to_yaml(c) : key_table(c, view == ConfigView::keys_tsv));
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitUsage;
  }
  return kExitOk;
}

int run_config_check(const std::string& file) {
  try {
    (void)load_config(file);
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  fmt::print("{}: ok\n", file);
  return kExitOk;
}

}  // namespace mmprint::host
