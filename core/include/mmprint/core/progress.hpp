// A one-line progress display on standard error, shown only when it is a terminal: every
// long command's (mmprint's and mmprint-plot's).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace mmprint {

class Progress {
 public:
  // total: the amount of work (bytes, rows) when known.
  Progress(std::string label, std::optional<std::uint64_t> total, bool enabled);
  ~Progress();  // clears the line

  // Cheap to call often: redraws at most 5 times a second.
  void update(std::uint64_t done) {
    if (enabled_ && ++calls_ % 4096 == 0) redraw(done);
  }
  void clear();
  bool enabled() const { return enabled_; }
  // For work that calls seldom (every few thousand rows) or is paced by a clock (a print in
  // real time): checks the time on every call, and shows `detail` after the bar ("line
  // 1 234, layer 12"; empty: how much of the total is done).
  void update_now(std::uint64_t done, const std::string& detail = {}) {
    if (enabled_) {
      detail_ = detail;
      redraw(done);
    }
  }

 private:
  void redraw(std::uint64_t done);

  std::string label_, detail_;
  std::optional<std::uint64_t> total_;
  bool enabled_;
  bool shown_ = false;
  std::uint64_t calls_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

// True when standard error is a terminal.
bool stderr_is_terminal();

}  // namespace mmprint
