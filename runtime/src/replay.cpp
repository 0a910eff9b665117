#include "mmprint/runtime/replay.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>

#include "mmprint/core/csv_columns.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/drivers/md25_interface.hpp"
#include "mmprint/runtime/extruder_steps.hpp"

namespace mmprint::runtime {

ReplayReport replay(const std::string& path, Machine& machine, const Config& config,
                    const Operator& op,
                    const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  static constexpr std::array<std::string_view, 8> kColumns = {
      "t", "line", "beta_left", "beta_right", "beta_rot", "beta_z", "beta_r", "e"};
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
    const bool more = csv.next(next);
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
