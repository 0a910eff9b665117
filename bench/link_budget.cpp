// The link budget (issue 6, section 6): the host on its real serial stack (Asio, the session,
// the codec) against the simulated bridge behind a pseudo-terminal, one `set_beta` per
// control period at 100 Hz and at 200 Hz. Prints the bytes per control cycle each way, the
// line's utilisation at 115200 baud 8N1 (11 520 bytes/s each way) and the round trip — from
// the command queued to its `encoders` answer back in the host — as percentiles.
//
//   build/bench/link_budget [SECONDS per rate, default 5] [--firmware ELF]
// With --firmware, the bridge is the firmware's own image in the emulated AVR (its I2C bus at
// 100 kHz to the emulated MD25s): the round trip then includes the bus, and the firmware's
// load and turnaround are printed too.
// Targets: ≤ 50 % of the line used each way at both rates, and the figures README.md quotes
// (bench/figures.hpp). Exit 1 when one is missed.
//
// The simulated bridge runs its loop every millisecond, as the firmware does, and is given no
// extra latency (sim.link.latency = 0): the round trip is the link's own.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "figures.hpp"
#include "mmprint/avr/firmware_bridge.hpp"
#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/drivers/serial_link.hpp"
#include "mmprint/runtime/sim_bridge.hpp"
#include "mmprint/sim/pty.hpp"
#include "mmprint/sim/simulated_bridge.hpp"

namespace {

using namespace mmprint;
using clock_type = std::chrono::steady_clock;

struct Figures {
  double rate = 0;
  double out_per_cycle = 0, in_per_cycle = 0;  // [bytes]
  double out_use = 0, in_use = 0;              // [1] of 11 520 bytes/s
  std::vector<double> rtt;                     // [ms]
  std::uint64_t resent = 0, missing = 0;
  std::string bridge;                      // the simulated bridge's own account
  double avr_load = 0, turnaround_ms = 0;  // the firmware's, in the emulated AVR (p50)
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

Figures run(double rate, double seconds, const std::string& firmware) {
  Config config = default_config();
  config.sim.link.latency = 0;
  sim::Pty pty("");
  const std::unique_ptr<sim::SimulatedBridge> made = runtime::make_sim_bridge(config, firmware);
  sim::SimulatedBridge& bridge = *made;
  std::atomic<bool> stop{false};
  // The bridge: its millisecond loop, in real time, on its own thread.
  std::thread device([&] {
    auto next = clock_type::now();
    std::uint8_t in[512];
    while (!stop) {
      for (std::size_t n; (n = pty.read(in, sizeof in)) > 0;) bridge.receive(in, n);
      pty.write(bridge.advance(1));
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  });
  Figures f;
  f.rate = rate;
  {
    drivers::BridgeLink link;
    drivers::SerialLink serial({pty.slave_name()}, link);
    for (const auto until = clock_type::now() + std::chrono::seconds(3); !link.connected();) {
      if (clock_type::now() > until)
        throw DeviceError(pty.slave_name(), runtime::no_bridge_message(link.health(), 3));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    link.configure({});
    link.write(drivers::MotorCommand{});
    if (!link.drain(1.0)) throw DeviceError(pty.slave_name(), "the bridge took no command");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::uint64_t out0 = serial.bytes_out(), in0 = serial.bytes_in();
    const std::uint64_t applied0 = link.health().commands_applied;
    const std::uint64_t resent0 = link.health().session.resent;
    const auto n = static_cast<int>(std::lround(rate * seconds));
    const auto period = std::chrono::duration<double>(1.0 / rate);
    const auto start = clock_type::now();
    for (int k = 1; k <= n; ++k) {
      drivers::MotorCommand c;
      c.beta = {static_cast<std::uint8_t>(120 + k % 16), 136, 128, 129, 127};
      const auto t0 = clock_type::now();
      link.write(c);
      // Its answer: the bridge's count of applied commands reaches this one.
      const auto deadline = start + std::chrono::duration_cast<clock_type::duration>(period * k);
      bool answered = false;
      while (clock_type::now() < deadline) {
        if (link.health().commands_applied >= applied0 + static_cast<std::uint64_t>(k)) {
          answered = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
      if (answered)
        f.rtt.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
      else
        ++f.missing;  // not within its period (counted, not timed)
      std::this_thread::sleep_until(deadline);
    }
    const double elapsed = std::chrono::duration<double>(clock_type::now() - start).count();
    const double out = static_cast<double>(serial.bytes_out() - out0);
    const double in = static_cast<double>(serial.bytes_in() - in0);
    f.out_per_cycle = out / n;
    f.in_per_cycle = in / n;
    f.out_use = out / elapsed / 11520.0;
    f.in_use = in / elapsed / 11520.0;
    f.resent = link.health().session.resent - resent0;
    link.write(drivers::MotorCommand{});
    link.drain(1.0);
  }
  stop = true;
  device.join();
  f.bridge = bridge.summary();
  if (const auto* avr = dynamic_cast<const avr::FirmwareBridge*>(&bridge)) {
    f.avr_load = avr->figures().load();
    f.turnaround_ms = avr->figures().turnaround(0.5) * 1e-3;
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 5.0;
  std::string firmware;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--firmware" && i + 1 < argc)
      firmware = argv[++i];
    else
      seconds = std::atof(argv[i]);
  }
  try {
    std::vector<Figures> all;
    for (const double rate : {100.0, 200.0}) all.push_back(run(rate, seconds, firmware));
    fmt::print(
        "link budget over a pseudo-terminal, 115200 baud 8N1 (11 520 bytes/s each way), "
        "{:.0f} s per rate; the bridge: {}\n",
        seconds, firmware.empty() ? "its logic in process" : firmware + " in an emulated AVR");
    fmt::print("{:>6} {:>16} {:>16} {:>9} {:>9} {:>28} {:>7}\n", "rate", "host→bridge",
               "bridge→host", "use out", "use in", "round trip p50/p95/p99/max", "late");
    bench::Figures table;
    for (const Figures& f : all) {
      fmt::print(
          "{:>4.0f}Hz {:>9.1f} B/cyc {:>9.1f} B/cyc {:>8.1f}% {:>8.1f}% {:>8.2f} {:>5.2f} "
          "{:>5.2f} {:>5.2f} ms {:>7}\n",
          f.rate, f.out_per_cycle, f.in_per_cycle, 100 * f.out_use, 100 * f.in_use,
          percentile(f.rtt, 0.5), percentile(f.rtt, 0.95), percentile(f.rtt, 0.99),
          percentile(f.rtt, 1.0), f.missing);
      // The design's target, and the figures README.md and docs/performance.md quote.
      table.at_most(fmt::format("{:.0f} Hz: the line's use, host to bridge", f.rate),
                    100 * f.out_use, 50, "%");
      table.at_most(fmt::format("{:.0f} Hz: the line's use, bridge to host", f.rate),
                    100 * f.in_use, 50, "%");
    }
    table.near("100 Hz: the line's use, host to bridge (as quoted)", 100 * all[0].out_use, 13.2,
               "%");
    table.near("100 Hz: the line's use, bridge to host (as quoted)", 100 * all[0].in_use, 19.3,
               "%");
    if (!firmware.empty()) {
      for (const Figures& f : all) fmt::print("{:>4.0f}Hz: {}\n", f.rate, f.bridge);
      table.near("100 Hz: the AVR's load", 100 * all[0].avr_load, 55, "%");
      table.near("100 Hz: a command in to its answer out, in the AVR, p50", all[0].turnaround_ms,
                 4.4, "ms");
    }
    return table.report() ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "link_budget: {}\n", e.what());
    return 2;
  }
}
