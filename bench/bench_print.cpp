// `mmprint print PART --sim --fast` as a user runs it (the binary, its hand-over to
// mmprint-vision included), with the cameras and with odometry alone, side by side in one run
// (issue 19, point 8: ≥ 100× real time with the cameras on this 2-core machine). Counter
// real_time_factor: the simulated job's duration over the wall-clock time of the run.
//
// What makes the cameras cheap (docs/performance.md): the simulator renders a pair when it
// arrives, only in the windows the host's search will read (the targets its prediction puts
// in view, within a gate that follows the prediction's error), the two cameras' images on
// two cores; the kernels of the blur and the search's statistics are made once.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <regex>
#include <stdexcept>
#include <string>

namespace {

struct Run {
  double simulated = 0;  // [s] the job's simulated duration, from the summary
  std::string summary;
};

// The print's summary line "duration  46 min 33 s simulated in …".
double simulated_seconds(const std::string& out) {
  static const std::regex duration(R"((?:(\d+) h )?(?:(\d+) min )?([0-9.]+) s simulated in)");
  std::smatch m;
  if (!std::regex_search(out, m, duration))
    throw std::runtime_error("no 'simulated in' line in the print's summary:\n" + out);
  return (m[1].matched ? 3600 * std::stod(m[1]) : 0) + (m[2].matched ? 60 * std::stod(m[2]) : 0) +
         std::stod(m[3]);
}

Run print(const std::string& part, bool cameras) {
  const std::string cmd = fmt::format("'{}' print '{}' --sim --fast {}2>/dev/null", MMPRINT_BINARY,
                                      part, cameras ? "" : "--no-vision ");
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + cmd);
  Run r;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;)
    r.summary.append(buf.data(), n);
  const int status = ::pclose(p);
  // 0, or 4 (outside print.tolerance: a verdict, not a failure of the run being timed).
  if (status == -1 || !WIFEXITED(status) || (WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 4))
    throw std::runtime_error(fmt::format("{} failed (status {}):\n{}", cmd, status, r.summary));
  r.simulated = simulated_seconds(r.summary);
  return r;
}

void BM_Print(benchmark::State& state, const std::string& part, bool cameras) {
  double simulated = 0, wall = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    Run r;
    try {
      r = print(part, cameras);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated += r.simulated;
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
}

const std::string kCube = MMPRINT_SOURCE_DIR "/examples/parts/cube20.gcode";
const std::string kRail = MMPRINT_SOURCE_DIR "/examples/parts/rail600.gcode";

void BM_PrintCubeCameras(benchmark::State& s) { BM_Print(s, kCube, true); }
void BM_PrintCubeOdometry(benchmark::State& s) { BM_Print(s, kCube, false); }
void BM_PrintRailCameras(benchmark::State& s) { BM_Print(s, kRail, true); }
void BM_PrintRailOdometry(benchmark::State& s) { BM_Print(s, kRail, false); }

}  // namespace

// One run of the cube (46 min simulated) each; rail600 three times (its 3 minutes).
BENCHMARK(BM_PrintCubeCameras)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PrintCubeOdometry)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PrintRailCameras)->Iterations(3)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PrintRailOdometry)->Iterations(3)->UseRealTime()->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
