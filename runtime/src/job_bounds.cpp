#include "mmprint/runtime/job_bounds.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <system_error>

#include "mmprint/core/error.hpp"
#include "mmprint/core/line_reader.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/planner/trajectory.hpp"

namespace mmprint::runtime {

std::string job_too_long(double reached, double most) {
  return fmt::format(
      "the job reaches {} here, more than gcode.max_job_duration ({}): a feed or a dwell this "
      "slow is a mistake (raise the key for a job that is not)",
      format_duration(reached), format_duration(most));
}

JobSize size_job(const std::string& file, const Config& config, const std::string& output) {
  JobSize size;
  std::error_code ec;
  if (file == "-" || !std::filesystem::is_regular_file(file, ec)) return size;
  gcode::Reader reader(open_source(file), file, config, {});  // its warnings come in the run
  planner::Planner planner(config);
  const double most = config.gcode.max_job_duration;
  const auto take_segments = [&] {
    planner::Segment segment;
    while (planner.pop(segment)) {
      size.duration += segment.duration;
      if (size.duration > most)
        throw InputError({file, segment.line, 1}, job_too_long(size.duration, most));
    }
  };
  while (const gcode::Item* item = reader.next()) {
    if (item->type == gcode::Item::Type::move)
      planner.add(item->move);
    else if (item->action.kind == ActionKind::emergency_stop)
      break;  // the job ends there
    else
      planner.add(item->action);
    take_segments();
  }
  planner.finish();
  take_segments();
  size.known = true;
  size.rows = static_cast<std::uint64_t>(size.duration * config.control.rate_hz) + 2;
  if (!output.empty()) {
    const std::filesystem::path dir = std::filesystem::absolute(output, ec).parent_path();
    const std::filesystem::space_info disk = std::filesystem::space(dir, ec);
    const std::uint64_t csv = size.rows * kTrajectoryRowBytes;
    if (!ec && disk.available < csv + kDiskReserve)
      throw Error(fmt::format(
          "{}: error: the job's CSV would take about {} ({} rows: {} at {:g} Hz), and {} is "
          "free on its disk (at least {} must stay free)",
          output, format_bytes(csv), format_count(size.rows), format_duration(size.duration),
          config.control.rate_hz, format_bytes(disk.available), format_bytes(kDiskReserve)));
  }
  return size;
}

}  // namespace mmprint::runtime
