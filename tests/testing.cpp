#include "testing.hpp"

#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mmprint/core/error.hpp"

namespace mmprint::testing {

std::vector<Move> Run::moves() const {
  std::vector<Move> out;
  for (const auto& it : items)
    if (it.type == gcode::Item::Type::move) out.push_back(it.move);
  return out;
}

std::vector<Action> Run::actions(ActionKind kind) const {
  std::vector<Action> out;
  for (const auto& it : items)
    if (it.type == gcode::Item::Type::action && it.action.kind == kind) out.push_back(it.action);
  return out;
}

std::vector<Action> Run::actions() const {
  std::vector<Action> out;
  for (const auto& it : items)
    if (it.type == gcode::Item::Type::action && it.action.kind != ActionKind::limits)
      out.push_back(it.action);
  return out;
}

std::size_t Run::warnings() const {
  std::size_t n = 0;
  for (const auto& d : diagnostics) n += d.severity == gcode::Diagnostic::Severity::warning;
  return n;
}

Config machine_frame_config() {
  Config c = default_config();
  c.part.origin.setZero();
  return c;
}

Run run(std::string_view text, const Config& config, bool strict) {
  Run r;
  gcode::Options o;
  o.strict = strict;
  o.on_diagnostic = [&r](const gcode::Diagnostic& d) { r.diagnostics.push_back(d); };
  gcode::Reader reader(memory_source(text), "test.gcode", config, o);
  while (const gcode::Item* it = reader.next()) r.items.push_back(*it);
  return r;
}

std::string error_of(std::string_view text, const Config& config, bool strict) {
  try {
    run(text, config, strict);
  } catch (const InputError& e) {
    return fmt::format("{}:{}: {}", e.where().line, e.where().column, e.message());
  }
  return "";
}

namespace {
std::string num(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  std::string s =
      fmt::format("{:.{}f}", std::abs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v, decimals);
  return s;
}
}  // namespace

std::string trace(const std::vector<gcode::Item>& items) {
  std::string out;
  for (const auto& it : items) {
    if (it.type == gcode::Item::Type::move) {
      const Move& m = it.move;
      out += fmt::format(
          "{:>4} move {:<9} to {} {} {} mm  de {}  e {} mm  feed {} mm/s  acc {}  "
          "flow {}  T{}{}\n",
          m.line, to_string(m.kind), num(m.end.x() * 1e3, 4), num(m.end.y() * 1e3, 4),
          num(m.end.z() * 1e3, 4), num(m.de * 1e3, 5), num(m.e * 1e3, 5), num(m.feed * 1e3, 3),
          num(m.accel, 3), num(m.flow, 3), m.extruder,
          m.source == MoveSource::arc                ? "  arc"
          : m.source == MoveSource::home             ? "  home"
          : m.source == MoveSource::firmware_retract ? "  fw"
                                                     : "");
    } else {
      const Action& a = it.action;
      out += fmt::format("{:>4} {}", a.line, to_string(a.kind));
      switch (a.kind) {
        case ActionKind::limits: {
          const MotionLimits& l = a.limits;
          out +=
              fmt::format(" v {} {} {} a {} {} {} acc {} {} {} jd {} minf {} {}", l.max_velocity_xy,
                          l.max_velocity_z, l.max_velocity_e, l.max_accel_xy, l.max_accel_z,
                          l.max_accel_e, l.accel_print, l.accel_travel, l.accel_retract,
                          l.junction_deviation, l.min_feed_print, l.min_feed_travel);
          break;
        }
        case ActionKind::temperature:
          out += fmt::format(" {}{} {} degC{}", a.heater == Heater::bed ? "bed" : "hotend", a.index,
                             num(a.value, 1), a.wait ? " wait" : "");
          break;
        case ActionKind::message:
        case ActionKind::feature:
          out += fmt::format(" \"{}\"", a.text);
          break;
        case ActionKind::layer_change:
          out += fmt::format(" {} z {} mm{}", a.index, num(a.value * 1e3, 4),
                             a.inferred ? " inferred" : "");
          break;
        case ActionKind::progress:
          out += fmt::format(" {} % {} s", num(a.value, 1), num(a.value2, 1));
          break;
        default:
          out += fmt::format(" {} {}", num(a.value, 4), a.index);
      }
      out += "\n";
    }
  }
  return out;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mmprint_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult run_command(const std::string& command_line, const std::string& stdin_text) {
  static int counter = 0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mmprint_run_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string tag = std::to_string(counter++);
  const auto in = dir / ("in" + tag), out = dir / ("out" + tag), err = dir / ("err" + tag);
  std::ofstream(in) << stdin_text;
  const std::string cmd =
      command_line + " <" + in.string() + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out.string());
  r.err = read_file(err.string());
  std::error_code ec;
  for (const auto& f : {in, out, err}) std::filesystem::remove(f, ec);
  std::filesystem::remove(dir, ec);  // the process's directory, empty again
  return r;
}

Move straight_move(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double feed, double accel) {
  Move m;
  m.start = a;
  m.end = b;
  m.feed = feed;
  m.accel = accel;
  return m;
}

}  // namespace mmprint::testing
