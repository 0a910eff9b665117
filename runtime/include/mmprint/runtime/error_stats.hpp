// The nozzle error's distribution over a print: exact RMS and maximum, and an exact 95th
// percentile — of every sample kept (as float, 4 bytes a period: 23 h at 200 Hz in 64 MiB).
// Past that many, they and the rest go into logarithmic bins a ten-thousandth wide, from
// 1 nm to 1 km (2 MiB), and the percentile says it is approximate. Nothing is clamped.
#pragma once

#include <cstdint>
#include <vector>

namespace mmprint::runtime {

class ErrorStats {
 public:
  static constexpr std::uint64_t kKeptByDefault = std::uint64_t{1} << 24;
  explicit ErrorStats(std::uint64_t keep = kKeptByDefault);

  void add(double e);  // [m] one sample, ≥ 0 (a NaN counts as the largest possible)
  std::uint64_t count() const { return n_; }
  double rms() const;
  double max() const { return max_; }
  // The q-quantile (0 < q ≤ 1), nearest rank: the smallest sample with at least q·n of the
  // samples at or below it; 0 with no sample.
  double quantile(double q) const;
  double p95() const { return quantile(0.95); }
  bool exact() const { return n_ <= keep_; }  // quantile() is a sample's own value

 private:
  std::uint64_t keep_;
  std::uint64_t n_ = 0;
  double sum2_ = 0, max_ = 0;
  mutable std::vector<float> kept_;  // reordered by quantile()
  std::vector<std::uint64_t> bins_;  // empty while every sample is kept
};

}  // namespace mmprint::runtime
