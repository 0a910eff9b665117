// G-code front end throughput: bytes -> lines -> words -> Moves and Actions.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include <cstdio>
#include <string>

#include "gcode_generator.hpp"
#include "host_reference.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/gcode/lexer.hpp"
#include "mmprint/gcode/reader.hpp"

namespace {

const std::string& job() {
  static const std::string text = [] {
    std::string s;
    mmprint::bench::generate_gcode(s, 1'000'000);
    return s;
  }();
  return text;
}

std::uint64_t count_lines(const std::string& s) {
  std::uint64_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// The whole front end from memory: line splitting, lexing, interpretation, arc chords.
void BM_ReaderFromMemory(benchmark::State& state) {
  const std::string& text = job();
  const mmprint::Config config = mmprint::default_config();
  std::uint64_t items = 0;
  for (auto _ : state) {
    mmprint::gcode::Reader reader(mmprint::memory_source(text), "bench", config);
    while (const mmprint::gcode::Item* it = reader.next()) {
      benchmark::DoNotOptimize(it);
      ++items;
    }
  }
  const double lines = static_cast<double>(count_lines(text));
  state.counters["lines/s"] =
      benchmark::Counter(lines * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["items/s"] =
      benchmark::Counter(static_cast<double>(items), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<int64_t>(text.size()) * state.iterations());
}
BENCHMARK(BM_ReaderFromMemory)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same through a file: adds the read(2) calls (the file is in the page cache).
void BM_ReaderFromFile(benchmark::State& state) {
  const std::string& text = job();
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("mmprint_bench_gcode_" + std::to_string(::getpid()) + ".gcode"))
          .string();
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const mmprint::Config config = mmprint::default_config();
  // The host's reference job between the iterations, outside the timing: the machine's speed
  // changes within seconds, so its time is taken beside each of the reader's.
  double read_s = 0, reference_s = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    mmprint::gcode::Reader reader(mmprint::open_source(path), path, config);
    while (const mmprint::gcode::Item* it = reader.next()) benchmark::DoNotOptimize(it);
    read_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    reference_s += mmprint::bench::host_reference_job();
    state.ResumeTiming();
  }
  std::remove(path.c_str());
  const double lines = static_cast<double>(count_lines(text));
  state.counters["lines/s"] =
      benchmark::Counter(lines * state.iterations(), benchmark::Counter::kIsRate);
  // Lines read in the time the reference job takes (host_reference.hpp).
  state.counters["lines/reference"] = lines * reference_s / read_s;
  state.SetBytesProcessed(static_cast<int64_t>(text.size()) * state.iterations());
}
BENCHMARK(BM_ReaderFromFile)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The lexer alone, line by line.
void BM_LexerOnly(benchmark::State& state) {
  const std::string& text = job();
  mmprint::gcode::Block block;
  mmprint::gcode::LexError error;
  std::uint64_t lines = 0;
  for (auto _ : state) {
    std::size_t pos = 0;
    while (pos < text.size()) {
      const std::size_t nl = text.find('\n', pos);
      const std::string_view line(text.data() + pos, nl - pos);
      benchmark::DoNotOptimize(
          mmprint::gcode::lex_line(line, block, error, &mmprint::gcode::is_opaque));
      pos = nl + 1;
      ++lines;
    }
  }
  state.counters["lines/s"] =
      benchmark::Counter(static_cast<double>(lines), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LexerOnly)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The host's own speed (host_reference.hpp), to say which of the machine's phases this run's
// rates were measured in; BM_ReaderFromFile's lines/reference times the job between its own
// iterations instead.
void BM_HostReference(benchmark::State& state) { mmprint::bench::host_reference(state); }
BENCHMARK(BM_HostReference)->Unit(benchmark::kMillisecond)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
