#include "mmprint/runtime/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mmprint::runtime {

namespace {
constexpr double kLow = 1e-9;      // [m] the first bin's upper edge: below it, all one bin
constexpr double kHigh = 1e3;      // [m] the last bin's lower edge: above it, all one bin
constexpr double kWidth = 1e-4;    // relative width of a bin
const double kLogWidth = std::log1p(kWidth);
const auto kBins = static_cast<std::size_t>(std::ceil(std::log(kHigh / kLow) / kLogWidth)) + 2;

std::size_t bin_of(double e) {
  if (!(e > kLow)) return e != e ? kBins - 1 : 0;  // NaN: the last
  const double k = std::ceil(std::log(e / kLow) / kLogWidth);
  return static_cast<std::size_t>(std::min(k, static_cast<double>(kBins - 1)));
}
double upper_edge(std::size_t bin) { return kLow * std::exp(static_cast<double>(bin) * kLogWidth); }
}  // namespace

ErrorStats::ErrorStats(std::uint64_t keep) : keep_(keep) {}

void ErrorStats::add(double e) {
  if (e != e) e = std::numeric_limits<double>::infinity();
  ++n_;
  sum2_ += e * e;
  max_ = std::max(max_, e);
  if (n_ <= keep_) {
    kept_.push_back(static_cast<float>(e));
    return;
  }
  if (bins_.empty()) {  // past the samples kept: they go into the bins, and so does the rest
    bins_.assign(kBins, 0);
    for (const float k : kept_) ++bins_[bin_of(k)];
    kept_.clear();
    kept_.shrink_to_fit();
  }
  ++bins_[bin_of(e)];
}

double ErrorStats::rms() const {
  return n_ ? std::sqrt(sum2_ / static_cast<double>(n_)) : 0.0;
}

double ErrorStats::quantile(double q) const {
  if (n_ == 0) return 0;
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n_) -
                                              1e-9)));
  if (exact()) {
    const auto at = kept_.begin() + static_cast<std::ptrdiff_t>(rank - 1);
    std::nth_element(kept_.begin(), at, kept_.end());
    return std::min<double>(*at, max_);  // the float of the sample, never above the exact max
  }
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i)
    if ((seen += bins_[i]) >= rank) return std::min(upper_edge(i), max_);
  return max_;
}

}  // namespace mmprint::runtime
