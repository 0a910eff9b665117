#include "host_reference.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>

namespace mmprint::bench {
namespace {

constexpr int kCalls = 1000000;

double sweep() {
  double acc = 0;
  for (int i = 0; i < kCalls; ++i) {
    double s, c;
    ::sincos(0.3 + i * 1e-7, &s, &c);
    acc += s * c;
  }
  return acc;
}

}  // namespace

double host_reference_job() {
  const auto t0 = std::chrono::steady_clock::now();
  double acc = sweep();
  benchmark::DoNotOptimize(acc);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void host_reference(benchmark::State& state) {
  std::int64_t calls = 0;
  for (auto _ : state) {
    double acc = sweep();
    benchmark::DoNotOptimize(acc);
    calls += kCalls;
  }
  state.counters["ns/sincos"] = benchmark::Counter(
      static_cast<double>(calls), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
}

}  // namespace mmprint::bench
