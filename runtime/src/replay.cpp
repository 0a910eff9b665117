#include "mmprint/runtime/replay.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "mmprint/core/csv_columns.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/stop.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/drivers/md25_interface.hpp"
#include "mmprint/runtime/extruder_steps.hpp"

namespace mmprint::runtime {

namespace {

constexpr std::array<std::string_view, 8> kColumns = {
    "t", "line", "beta_left", "beta_right", "beta_rot", "beta_z", "beta_r", "e"};
constexpr double kMostFilament = 1e6;  // [mm] of filament either way: a kilometre

// The whole CSV read once before the robot moves: every row's place, bytes and filament, and
// the time between rows, which the bridge must see a command within (its watchdog). Throws
// InputError naming the first row at fault; nothing has been sent when it does.
void check_rows(const std::string& path, const Config& config) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError({path, 0, 0},
                     "is not a regular file: replay reads the whole CSV before the robot moves, "
                     "then again as it sends it");
  CsvColumns csv(path, kColumns, "a trajectory CSV written by 'mmprint dry-run'");
  const double most_gap = drivers::BridgeLinkOptions{}.watchdog_ms / 1000.0;  // [s]
  const double steps_per_mm = config.print_head.extruder_steps / 1000.0;
  std::array<double, 8> row{};
  double t_before = 0, e_before = 0;
  bool first = true;
  while (csv.next(row)) {
    const auto bad = [&](std::string what) {
      throw InputError({path, csv.line(), 0}, std::move(what));
    };
    const double t = row[0], line = row[1], e = row[7];
    if (!std::isfinite(t) || t < 0) bad(fmt::format("t = {}: not a time from the start", t));
    if (!(line >= 0 && line <= 9007199254740992.0 && line == std::floor(line)))
      bad(fmt::format("line = {}: not a line number", line));
    for (std::size_t i = 0; i < drivers::kMotors; ++i) {
      const double b = row[2 + i];
      if (!(b >= 0 && b <= 255 && b == std::floor(b)))
        bad(fmt::format("{} = {}: not a byte", kColumns[2 + i], b));
    }
    if (!(std::abs(e) <= kMostFilament))
      bad(fmt::format("e = {} mm: not a filament position (at most {:g} mm either way)", e,
                      kMostFilament));
    if (!first) {
      const double dt = t - t_before;
      if (!(dt > 0))
        bad(fmt::format("t = {} s does not come after the row before ({} s)", t, t_before));
      if (dt > most_gap)
        bad(fmt::format(
            "t = {} s comes {:.3f} s after the row before: the bridge stops every motor {:.3f} s "
            "after its last command (a dry run's rows are a control period apart)",
            t, dt, most_gap));
      const double steps = std::abs(e - e_before) * steps_per_mm;
      if (steps > 32767)
        bad(
            fmt::format("e moves {:.3f} mm in {:.3f} s: {:.0f} extruder steps, more than one "
                        "command carries (32 767)",
                        e - e_before, dt, steps));
    }
    first = false;
    t_before = t;
    e_before = e;
  }
}

}  // namespace

ReplayReport replay(const std::string& path, Machine& machine, const Config& config,
                    const Operator& op,
                    const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  check_rows(path, config);  // before anything moves
  CsvColumns csv(path, kColumns, "a trajectory CSV written by 'mmprint dry-run'");
  ReplayReport r;
  // Each row's bytes hold until the next row; the extruder's steps bring it to the next row's
  // e by then: one row of lookahead.
  std::array<double, 8> row{}, next{};
  bool have = csv.next(row);
  machine.connect(drivers::Md25Interface(config).settings());
  const auto start = std::chrono::steady_clock::now();
  ExtruderSteps extruder(config.print_head.extruder_steps, units::mm_to_m(row[7]));
  while (have) {
    bool more = false;
    try {
      more = csv.next(next);
    } catch (const Stopped&) {  // a signal woke the read: stop at once
      r.interrupted = true;
      break;
    }
    drivers::MotorCommand c;
    double dt = 0;
    if (more) {
      dt = next[0] - row[0];
      if (!(dt > 0))
        throw InputError(
            {path, csv.line(), 0},
            fmt::format("t = {} s does not come after the row before ({} s)", next[0], row[0]));
      c.extruder = extruder.to(units::mm_to_m(next[7]));
    }
    for (std::size_t i = 0; i < drivers::kMotors; ++i) {
      const double b = row[2 + i];
      if (!(b >= 0 && b <= 255 && b == std::floor(b)))
        throw InputError({path, csv.line(), 0},
                         fmt::format("{} = {}: not a byte", kColumns[2 + i], b));
      c.beta[i] = static_cast<std::uint8_t>(b);
    }
    machine.write(c);
    r.last_line = static_cast<std::uint64_t>(row[1]);
    ++r.rows;
    if (progress) progress(csv.bytes_read(), r.last_line);
    r.failure = machine.failure();
    if (!r.failure.empty()) break;
    if (op.interrupted()) {
      r.interrupted = true;
      break;
    }
    if (more) machine.end_period(dt);
    row = next;
    have = more;
  }
  machine.stop(r.interrupted || !r.failure.empty());
  const bool drained = machine.settle();
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!drained && r.failure.empty() && !r.interrupted)
    throw DeviceError(machine.name(), "the bridge did not acknowledge the last commands");
  return r;
}

}  // namespace mmprint::runtime
