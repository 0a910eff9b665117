#include "mmprint/core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "mmprint/core/text.hpp"

namespace mmprint {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::optional<std::uint64_t> total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {
  start_ = last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { clear(); }

void Progress::clear() {
  if (shown_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }
}

void Progress::redraw(std::uint64_t done) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line;
  if (total_ && *total_ > 0) {
    const double f = std::min(1.0, static_cast<double>(done) / static_cast<double>(*total_));
    const int width = 30;
    const int filled = static_cast<int>(f * width);
    const double eta = f > 0 ? elapsed * (1 - f) / f : 0;
    line = fmt::format("{} [{}{}] {:3.0f}%  {}{}ETA {}", label_, std::string(filled, '#'),
                       std::string(width - filled, '.'), 100 * f,
                       detail_.empty()
                           ? fmt::format("{} of {}", format_bytes(done), format_bytes(*total_))
                           : detail_,
                       "  ", format_duration(eta));
  } else {
    line = fmt::format("{} {} read", label_, format_bytes(done));
  }
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace mmprint
