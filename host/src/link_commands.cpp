// mmprint sim --pty-link PATH: the simulated bridge and robot on a pseudo-terminal, in real
// time, until stopped. mmprint replay CSV --port DEV: a dry-run's bytes streamed to a bridge.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>
#include <vector>

#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/drivers/serial_link.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/host/link.hpp"
#include "mmprint/host/progress.hpp"
#include "mmprint/host/text.hpp"
#include "mmprint/host/vision_hook.hpp"
#include "mmprint/protocol/messages.hpp"
#include "mmprint/sim/bridge_sim.hpp"
#if MMPRINT_HAVE_SIMAVR
#include "mmprint/avr/firmware_bridge.hpp"
#endif
#include "csv_columns.hpp"
#include "mmprint/sim/pty.hpp"
#include "number_csv.hpp"

namespace mmprint::host {

std::unique_ptr<sim::SimulatedBridge> make_sim_bridge(const Config& config,
                                                      const std::string& firmware) {
  if (firmware.empty()) return std::make_unique<sim::BridgeSim>(config);
#if MMPRINT_HAVE_SIMAVR
  return std::make_unique<avr::FirmwareBridge>(config, firmware);
#else
  throw DeviceError(firmware,
                    "this mmprint was built without simavr (Debian: libsimavr-dev): it cannot "
                    "run the firmware's image");
#endif
}

int run_sim(const SimOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  const bool streams = !o.no_cameras && config.vision.enabled && config.sim.camera.stream_port > 0;
  if (streams && !served_cameras()) return run_with_cameras();  // mmprint-vision serves them
  try {
    // The cameras first: a port in use stops the sim before its link appears.
    std::unique_ptr<CameraStreams> cameras;
    if (streams) {
      try {
        cameras = served_cameras()(config);
      } catch (const DeviceError& e) {
        fmt::print(stderr,
                   "sim.camera.stream_port: {} (another mmprint sim? Set another port, or run "
                   "with --no-cameras)\n",
                   e.what());
        return kExitDevice;
      }
    }
    sim::Pty pty(o.pty_link);
    const std::unique_ptr<sim::SimulatedBridge> made = make_sim_bridge(config, o.firmware);
    sim::SimulatedBridge& bridge = *made;
    std::optional<NumberCsv> truth;
    if (!o.truth_log.empty()) truth.emplace(o.truth_log, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e");
    const int period_ms =
        std::max(1, static_cast<int>(std::lround(1000.0 / config.control.rate_hz)));
    fmt::print(
        "mmprint sim: the simulated bridge{} on {} (-> {}), 115200 baud 8N1; Ctrl-C stops, "
        "SIGUSR1 resets the bridge\n",
        o.firmware.empty() ? "" : fmt::format(" (the firmware {} in an emulated AVR)", o.firmware),
        o.pty_link, pty.slave_name());
    if (cameras)
      fmt::print(
          "mmprint sim: the cameras as MJPEG on {} and {} ({} fps; a browser shows both at {}); "
          "a print reads them with vision.cameras.left.source and .right.source set to these "
          "(examples/robots/sim-cameras.yaml)\n",
          cameras->url(0), cameras->url(1), config.sim.camera.fps,
          cameras->url(0).substr(0, cameras->url(0).rfind('/') + 1));
    std::fflush(stdout);
    Progress progress("sim", std::nullopt, !o.quiet && stderr_is_terminal());
    using clock = std::chrono::steady_clock;
    auto next = clock::now();
    std::uint64_t overruns = 0;
    std::uint8_t in[512];
    while (!interrupted() && (o.seconds <= 0 || bridge.time() < o.seconds)) {
      if (take_usr1_requests() > 0) {
        bridge.reset();
        progress.clear();
        fmt::print("mmprint sim: the bridge reset at t {:.3f} s\n", bridge.time());
        std::fflush(stdout);
      }
      for (std::size_t n; (n = pty.read(in, sizeof in)) > 0;) bridge.receive(in, n);
      pty.write(bridge.advance(1));
      if (cameras) {
        const sim::TrueQ& q = bridge.robot().q();
        cameras->set_pose(Eigen::Vector3d(q[0], q[1], q[2]));
      }
      if (truth && bridge.now_ms() % static_cast<std::uint32_t>(period_ms) == 0) {
        const sim::Robot& r = bridge.robot();
        const sim::TrueQ& q = r.q();
        const Eigen::Vector3d p = r.nozzle();
        // e: the steps the print head's stepper made, in mm of filament.
        const double e =
            static_cast<double>(bridge.extruder_steps()) / config.print_head.extruder_steps * 1e3;
        truth->row({r.time(), q[0], q[1], q[2], q[3], q[4], q[5], p.x(), p.y(), p.z(), e});
      }
      if (progress.enabled() && bridge.now_ms() % 200 == 0)
        progress.update_with(0, fmt::format("t {:.1f} s, {}", bridge.time(), bridge.activity()));
      next += std::chrono::milliseconds(1);
      const auto now = clock::now();
      if (now > next + std::chrono::milliseconds(50)) {  // the machine fell behind: catch up
        ++overruns;
        next = now;
      }
      std::this_thread::sleep_until(next);
    }
    progress.clear();
    if (truth) truth->commit();
    fmt::print(
        "mmprint sim: stopped after {:.1f} s: {}{}{}\n", bridge.time(), bridge.summary(),
        cameras ? "; " + cameras->summary() : std::string(),
        overruns ? fmt::format(", fell behind real time {} times", overruns) : std::string());
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitDevice;
  }
  return kExitOk;
}

int run_replay(const ReplayOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  try {
    static constexpr std::array<std::string_view, 8> kColumns = {
        "t", "line", "beta_left", "beta_right", "beta_rot", "beta_z", "beta_r", "e"};
    CsvColumns csv(o.csv, kColumns, "a trajectory CSV written by 'mmprint dry-run'");
    drivers::BridgeLinkOptions lo;
    lo.watchdog_ms = static_cast<std::uint16_t>(o.watchdog_ms);
    drivers::BridgeLink link(lo);
    drivers::SerialLink port({o.port, o.baud}, link,
                             [](const std::string& m) { fmt::print(stderr, "{}\n", m); });
    link.configure({});
    connect_or_throw(link, o.port);
    Progress progress("replay", csv.size(), !o.quiet && stderr_is_terminal());
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    // Each row's bytes hold until the next row; the extruder's steps bring it to the next
    // row's e by then: one row of lookahead.
    std::array<double, 8> row{}, next{};
    std::uint64_t rows = 0, line = 0;
    bool have = csv.next(row);
    const double t0 = row[0];
    ExtruderSteps extruder(loaded->print_head.extruder_steps, units::mm_to_m(row[7]));
    while (have) {
      const bool more = csv.next(next);
      std::this_thread::sleep_until(start + std::chrono::duration<double>(row[0] - t0));
      drivers::MotorCommand c;
      if (more) {
        const double dt = next[0] - row[0];
        if (!(dt > 0))
          throw InputError(
              {o.csv, csv.line(), 0},
              fmt::format("t = {} s does not come after the row before ({} s)", next[0], row[0]));
        c.extruder = extruder.to(units::mm_to_m(next[7]));
      }
      for (int i = 0; i < 5; ++i) {
        const double b = row[2 + static_cast<std::size_t>(i)];
        if (!(b >= 0 && b <= 255 && b == std::floor(b)))
          throw InputError(
              {o.csv, csv.line(), 0},
              fmt::format("{} = {}: not a byte", kColumns[2 + static_cast<std::size_t>(i)], b));
        c.beta[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(b);
      }
      link.write(c);
      line = static_cast<std::uint64_t>(row[1]);
      ++rows;
      const drivers::LinkHealth h = link.health();
      if (h.overflow || h.bridge_restarts > 0)
        throw DeviceError(o.port, fmt::format("{} after line {}; all motors stopped",
                                              h.overflow ? "the bridge stopped taking commands"
                                                         : "the bridge restarted",
                                              line));
      progress.update_with(csv.bytes_read(), fmt::format("line {}", format_count(line)));
      if (interrupted()) break;
      row = next;
      have = more;
    }
    if (interrupted()) {
      link.stop();  // at once: what is queued is dropped
    } else {
      link.write(drivers::MotorCommand{});  // the end: every motor to 128, after the rest
    }
    const bool drained = link.drain(1.0);
    progress.clear();
    const drivers::LinkHealth h = link.health();
    if (!drained)
      throw DeviceError(o.port, fmt::format("the bridge did not acknowledge the last {} commands",
                                            h.queued + h.in_flight));
    fmt::print("{}: {} rows streamed to {} over {}; the bridge applied {}, {} frames resent\n",
               o.csv, format_count(rows), o.port,
               format_duration(std::chrono::duration<double>(clock::now() - start).count()),
               format_count(h.commands_applied), format_count(h.session.resent));
    if (interrupted()) {
      fmt::print(stderr, "{}: interrupted after line {}; all motors stopped (β = 128)\n", o.csv,
                 line);
      return kExitInterrupted;
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitDevice;
  }
  return kExitOk;
}

std::string no_bridge_message(const drivers::LinkHealth& h, double seconds) {
  if (!h.last_error.empty()) return h.last_error;
  return fmt::format(
      "no answer from a bridge within {:.0f} s ({} good frames, {} bad came "
      "back): is the mmprint bridge firmware on it, at 115200 baud?",
      seconds, h.frames.frames, h.frames.bad_crc + h.frames.malformed + h.frames.overlong);
}

void connect_or_throw(drivers::BridgeLink& link, const std::string& port, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!link.connected()) {
    if (std::chrono::steady_clock::now() > until || interrupted())
      throw DeviceError(port, no_bridge_message(link.health(), timeout_s));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace mmprint::host
