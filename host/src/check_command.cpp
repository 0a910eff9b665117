// mmprint check: read a G-code file as the machine would, report what it would do.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "console.hpp"
#include "mmprint/core/atomic_file.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/progress.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/host/diagnostics.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "mmprint/runtime/job_bounds.hpp"
#include "mmprint/runtime/job_stats.hpp"

namespace mmprint::host {

namespace {

// Rounds away the noise below the printed precision so that no "-0.000000000" appears.
inline double clean(double v, double quantum) { return std::abs(v) < quantum / 2 ? 0.0 : v; }

// The --moves CSV: line, kind, x, y, z [m world], e [mm cumulative], feed [m/s].
class MovesCsv {
 public:
  MovesCsv(const std::string& path, const std::vector<std::string>& inputs) : file_(path, inputs) {
    buffer_.append(std::string_view("line,kind,x,y,z,e,feed\n"));
  }
  void add(const Move& m) {
    fmt::format_to(std::back_inserter(buffer_), "{},{},{:.9f},{:.9f},{:.9f},{:.6f},{:.6f}\n",
                   m.line, to_string(m.kind), clean(m.end.x(), 1e-9), clean(m.end.y(), 1e-9),
                   clean(m.end.z(), 1e-9), clean(units::m_to_mm(m.e), 1e-6), m.feed);
    if (buffer_.size() > (1 << 16)) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  void flush() {
    file_.write(std::string_view(buffer_.data(), buffer_.size()));
    buffer_.clear();
  }
  AtomicFile file_;
  fmt::memory_buffer buffer_;
};

std::string mm(double metres) { return fmt::format("{:.3f}", units::m_to_mm(metres)); }

void print_report(const gcode::Reader& reader, const runtime::JobStats& s, const DiagnosticLog& log,
                  bool halted, double planned) {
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

int run_check(const CheckOptions& o) {
  const std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  DiagnosticLog log;
  gcode::Options options;
  options.strict = o.strict;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };

  runtime::JobStats stats;
  try {
    std::unique_ptr<MovesCsv> csv;
    gcode::Reader reader(open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config, options);
    if (!o.moves_csv.empty())
      csv = std::make_unique<MovesCsv>(o.moves_csv, std::vector<std::string>{o.file, o.config});
    Progress progress("check", reader.size(), !o.quiet && stderr_is_terminal());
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
    progress.clear();
    if (csv) csv->commit();
    print_report(reader, stats, log, reader.halted(), planned);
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
