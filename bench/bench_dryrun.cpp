// The dry run end to end in process — G-code parsed, planned, sampled at the control rate,
// through the IK and the motor model, the CSV written to a file — on the 200 000-move part of
// gcode_generator.cpp. Counters: G-code lines and trajectory rows per second.
//
// Targets (issue 4, one core): ≥ 500 000 lines/s and ≥ 2 M rows/s with the CSV written. For
// scale: Klipper's batch mode (klippy -o, G-code to stepper commands) runs about 50 000
// lines/s on this machine; it is not a Debian package, so it cannot run beside this here.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "gcode_generator.hpp"
#include "host_reference.hpp"
#include "mmprint/runtime/dry_run.hpp"

namespace {

const std::string& part_file() {
  static const std::string path = [] {
    std::string part;
    mmprint::bench::generate_part(part, 200000);
    const std::string p =
        (std::filesystem::temp_directory_path() /
         ("mmprint_bench_part_" + std::to_string(::getpid()) + ".gcode"))
            .string();
    std::FILE* f = std::fopen(p.c_str(), "wb");
    std::fwrite(part.data(), 1, part.size(), f);
    std::fclose(f);
    return p;
  }();
  return path;
}

void BM_DryRun200kMoves(benchmark::State& state) {
  const mmprint::Config config = mmprint::default_config();
  const std::string out =
      (std::filesystem::temp_directory_path() /
       ("mmprint_bench_traj_" + std::to_string(::getpid()) + ".csv"))
          .string();
  std::uint64_t lines = 0, rows = 0, bytes = 0;
  for (auto _ : state) {
    // The last iteration's output goes first, outside the timing: deleting a 90-MB file drops
    // its pages from the cache (about 50 ms here), a cost of the old file, not of this run.
    state.PauseTiming();
    std::filesystem::remove(out);
    state.ResumeTiming();
    mmprint::gcode::Reader reader(mmprint::open_source(part_file()), part_file(), config);
    mmprint::runtime::TrajectoryCsv csv(out);
    mmprint::runtime::GcodePlan plan(reader, config);
    const auto r = mmprint::runtime::dry_run(plan, csv, config);
    csv.commit();
    lines += reader.lines();
    rows += r.rows;
    bytes += csv.bytes();
  }
  state.counters["lines/s"] = benchmark::Counter(static_cast<double>(lines), benchmark::Counter::kIsRate);
  state.counters["rows/s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
  state.counters["rows/line"] = static_cast<double>(rows) / static_cast<double>(lines);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  std::filesystem::remove(out);
}
// CPU: the whole process's (the file's flusher thread included, which only waits on the disk).
BENCHMARK(BM_DryRun200kMoves)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(2.0);

// The host's own speed in the same run (host_reference.hpp): the target is a ratio to it.
void BM_HostReference(benchmark::State& state) { mmprint::bench::host_reference(state); }
BENCHMARK(BM_HostReference)->Unit(benchmark::kMillisecond)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
