// A simulated serial line for the link's tests: one direction of a 115200-baud 8N1 line
// (11.52 bytes per ms) with a latency and the faults of a real one — lost bytes, flipped bits,
// bursts of noise, stalls (a USB hiccup: the bytes held, then delivered).
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

namespace mmprint::testing {

struct Faults {
  double byte_loss = 0;    // probability a byte is lost
  double bit_error = 0;    // probability a bit is flipped
  int burst_every_ms = 0;  // a burst of `burst_bytes` lost bytes this often (0: never)
  int burst_bytes = 50;
  int stall_every_ms = 0;  // the line carries nothing for `stall_ms` this often (0: never)
  int stall_ms = 200;
};

// One direction of a serial line: 11.52 bytes per ms (115200 baud, 8N1) and a latency.
class Line {
 public:
  Line(const Faults& f, unsigned seed, int latency_ms) : f_(f), rng_(seed), latency_(latency_ms) {}

  void send(const std::vector<std::uint8_t>& bytes, int now) {
    for (const std::uint8_t b : bytes) {
      // Serialised behind what is already on the line.
      wire_time_ = std::max(wire_time_, static_cast<double>(now)) + 1.0 / 11.52;
      queue_.push_back({wire_time_ + latency_, b});
    }
  }
  void send(const std::uint8_t* bytes, std::size_t n, int now) {
    send(std::vector<std::uint8_t>(bytes, bytes + n), now);
  }
  bool busy(int now) const { return wire_time_ > now + 1; }  // a full millisecond queued

  // The bytes that arrive by `now`, after the faults.
  std::vector<std::uint8_t> arrive(int now) {
    std::vector<std::uint8_t> out;
    const bool stalled =
        f_.stall_every_ms > 0 && now % f_.stall_every_ms < f_.stall_ms && now > f_.stall_ms;
    if (stalled) return out;  // held on the line (a USB hiccup): delivered after the stall
    while (!queue_.empty() && queue_.front().at <= now) {
      std::uint8_t b = queue_.front().byte;
      queue_.pop_front();
      // A burst: noise on the line for 50 byte times (4.3 ms) at the start of each period;
      // whatever is on the line then is lost.
      if (f_.burst_every_ms > 0 && now > f_.burst_every_ms &&
          (now % f_.burst_every_ms) * 11.52 < f_.burst_bytes) {
        ++lost_;
        continue;
      }
      if (uniform_(rng_) < f_.byte_loss) {
        ++lost_;
        continue;
      }
      for (int bit = 0; bit < 8; ++bit)
        if (uniform_(rng_) < f_.bit_error)
          b = static_cast<std::uint8_t>(b ^ (1u << bit)), ++flipped_;
      out.push_back(b);
    }
    return out;
  }
  long lost() const { return lost_; }
  long flipped() const { return flipped_; }

 private:
  struct Byte {
    double at;
    std::uint8_t byte;
  };
  Faults f_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int latency_;
  double wire_time_ = 0;
  std::deque<Byte> queue_;
  long lost_ = 0, flipped_ = 0;
};

}  // namespace mmprint::testing
