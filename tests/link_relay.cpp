// link_relay: a faulty serial line between host and bridge, for the integration tests
// (tests/link_faults.sh). It opens the bridge's port (a device, or `mmprint sim`'s link),
// makes a pseudo-terminal for the host at --link, and copies bytes both ways every
// millisecond through the faults asked for:
//
//   --loss P           each byte lost with probability P
//   --bit-error P      each bit flipped with probability P
//   --burst-every MS   every MS ms, the line carries noise for 50 byte times (4.3 ms)
//   --stall-every MS   every MS ms, nothing moves for --stall ms (then the held bytes go)
//   --stall MS         (default 200)
//   --disconnect-at S  at S seconds the host's end is cut (its pty closed) for 300 ms, then
//                      made again at the same path: the host sees its port go and come back
//   --seed N
//
// Runs until SIGINT/SIGTERM; prints what it did to the bytes.
#include <fcntl.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mmprint/core/error.hpp"
#include "mmprint/sim/pty.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

struct Faults {
  double loss = 0, bit_error = 0;
  int burst_every = 0, stall_every = 0, stall = 200;
  double disconnect_at = -1;
  unsigned seed = 1;
};

class Direction {
 public:
  Direction(const Faults& f, unsigned seed) : f_(f), rng_(seed) {}
  // The bytes that pass at `now_ms` (the held ones first).
  std::vector<std::uint8_t> pass(const std::uint8_t* in, std::size_t n, long now_ms) {
    held_.insert(held_.end(), in, in + n);
    std::vector<std::uint8_t> out;
    if (f_.stall_every > 0 && now_ms > f_.stall && now_ms % f_.stall_every < f_.stall) return out;
    const bool burst = f_.burst_every > 0 && now_ms > f_.burst_every &&
                       static_cast<double>(now_ms % f_.burst_every) * 11.52 < 50;
    for (std::uint8_t b : held_) {
      if (burst || u_(rng_) < f_.loss) {
        ++lost;
        continue;
      }
      for (int bit = 0; bit < 8; ++bit)
        if (u_(rng_) < f_.bit_error) b = static_cast<std::uint8_t>(b ^ (1u << bit)), ++flipped;
      out.push_back(b);
    }
    held_.clear();
    return out;
  }
  long lost = 0, flipped = 0;

 private:
  Faults f_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  std::vector<std::uint8_t> held_;
};

int open_raw(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return -1;
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, B115200);
  ::cfsetospeed(&t, B115200);
  ::tcsetattr(fd, TCSANOW, &t);
  return fd;
}

void write_all(int fd, const std::vector<std::uint8_t>& b) {
  std::size_t at = 0;
  for (int tries = 0; at < b.size() && tries < 100; ++tries) {
    const ssize_t n = ::write(fd, b.data() + at, b.size() - at);
    if (n > 0) at += static_cast<std::size_t>(n);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string device, link;
  Faults f;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--device")
      device = v;
    else if (k == "--link")
      link = v;
    else if (k == "--loss")
      f.loss = std::atof(v.c_str());
    else if (k == "--bit-error")
      f.bit_error = std::atof(v.c_str());
    else if (k == "--burst-every")
      f.burst_every = std::atoi(v.c_str());
    else if (k == "--stall-every")
      f.stall_every = std::atoi(v.c_str());
    else if (k == "--stall")
      f.stall = std::atoi(v.c_str());
    else if (k == "--disconnect-at")
      f.disconnect_at = std::atof(v.c_str());
    else if (k == "--seed")
      f.seed = static_cast<unsigned>(std::atoi(v.c_str()));
    else {
      std::fprintf(stderr, "link_relay: unknown option %s\n", k.c_str());
      return 1;
    }
  }
  if (device.empty() || link.empty()) {
    std::fprintf(stderr, "usage: link_relay --device PATH --link PATH [faults]\n");
    return 1;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  const int dev = open_raw(device);
  if (dev < 0) {
    std::fprintf(stderr, "link_relay: cannot open %s: %s\n", device.c_str(), std::strerror(errno));
    return 1;
  }
  try {
    auto host = std::make_unique<mmprint::sim::Pty>(link);
    Direction down(f, f.seed), up(f, f.seed + 1);
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    bool cut = false, reconnected = false;
    std::uint8_t buf[512];
    while (!g_stop) {
      const long now = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::steady_clock::now() - start)
                           .count();
      if (f.disconnect_at >= 0 && !cut && static_cast<double>(now) >= f.disconnect_at * 1000) {
        host.reset();  // the host's port is gone
        cut = true;
      }
      if (cut && !reconnected && static_cast<double>(now) >= f.disconnect_at * 1000 + 300) {
        host = std::make_unique<mmprint::sim::Pty>(link);
        reconnected = true;
      }
      std::size_t n = host ? host->read(buf, sizeof buf) : 0;
      write_all(dev, down.pass(buf, n, now));
      const ssize_t m = ::read(dev, buf, sizeof buf);
      const std::vector<std::uint8_t> back =
          up.pass(buf, m > 0 ? static_cast<std::size_t>(m) : 0, now);
      if (host) host->write(back);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
    std::printf("link_relay: lost %ld bytes down, %ld up; flipped %ld bits down, %ld up%s\n",
                down.lost, up.lost, down.flipped, up.flipped,
                cut ? "; cut the host's end once" : "");
  } catch (const mmprint::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  ::close(dev);
  return 0;
}
