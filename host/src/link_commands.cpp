// mmprint sim --pty-link PATH: the simulated bridge and robot on a pseudo-terminal, in real
// time, until stopped. mmprint replay CSV --port DEV: a dry-run's bytes streamed to a bridge.
#include <fmt/format.h>

#include <filesystem>
#include <optional>

#include "console.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/progress.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/runtime/machine.hpp"
#include "mmprint/runtime/replay.hpp"
#include "mmprint/runtime/sim_server.hpp"

namespace mmprint::host {

int run_sim(const SimOptions& o, const runtime::Cameras& cameras) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  const bool streams = !o.no_cameras && config.vision.enabled && config.sim.camera.stream_port > 0;
  if (streams && !cameras.served) return run_with_cameras();  // mmprint-vision serves them
  try {
    // The cameras first: a port in use stops the sim before its link appears.
    std::unique_ptr<runtime::CameraStreams> served;
    if (streams) {
      try {
        served = cameras.served(config);
      } catch (const DeviceError& e) {
        fmt::print(stderr,
                   "sim.camera.stream_port: {} (another mmprint sim? Set another port, or run "
                   "with --no-cameras)\n",
                   e.what());
        return kExitDevice;
      }
    }
    runtime::SimServer server(
        config, {o.pty_link, o.firmware, o.truth_log, o.seconds, {o.config, o.firmware}},
        std::move(served));
    fmt::print(
        "mmprint sim: the simulated bridge{} on {} (-> {}), 115200 baud 8N1; Ctrl-C stops, "
        "SIGUSR1 resets the bridge\n",
        o.firmware.empty() ? "" : fmt::format(" (the firmware {} in an emulated AVR)", o.firmware),
        o.pty_link, server.pty());
    if (const auto left = server.camera_url(0))
      fmt::print(
          "mmprint sim: the cameras as MJPEG on {} and {} ({} fps; a browser shows both at {}); "
          "a print reads them with vision.cameras.left.source and .right.source set to these "
          "(examples/robots/sim-cameras.yaml)\n",
          *left, *server.camera_url(1), config.sim.camera.fps,
          left->substr(0, left->rfind('/') + 1));
    std::fflush(stdout);
    Progress progress("sim", std::nullopt, !o.quiet && stderr_is_terminal());
    const runtime::SimServerReport r = server.run(
        terminal_operator(), take_usr1_requests,
        [&](double t, const std::string& activity) {
          if (progress.enabled())
            progress.update_now(0, fmt::format("t {:.1f} s, {}", t, activity));
        },
        [&](double t) {
          progress.clear();
          fmt::print("mmprint sim: the bridge reset at t {:.3f} s\n", t);
          std::fflush(stdout);
        });
    progress.clear();
    fmt::print(
        "mmprint sim: stopped after {:.1f} s: {}{}{}\n", r.time, r.bridge,
        r.cameras.empty() ? std::string() : "; " + r.cameras,
        r.overruns ? fmt::format(", fell behind real time {} times", r.overruns) : std::string());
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
    const runtime::Operator op = terminal_operator();
    runtime::MachineOptions m;
    m.kind = runtime::MachineOptions::Kind::port;
    m.port = o.port;
    m.baud = o.baud;
    const std::unique_ptr<runtime::Machine> machine = runtime::make_machine(*loaded, m, op);
    std::error_code size_error;
    const auto size = std::filesystem::file_size(o.csv, size_error);
    Progress progress("replay", size_error ? std::nullopt : std::optional<std::uint64_t>(size),
                      !o.quiet && stderr_is_terminal());
    const runtime::ReplayReport r =
        runtime::replay(o.csv, *machine, *loaded, op, [&](std::uint64_t bytes, std::uint64_t line) {
          if (progress.enabled())
            progress.update_now(bytes, fmt::format("line {}", format_count(line)));
        });
    progress.clear();
    fmt::print("{}: {} rows streamed to {} over {}", o.csv, format_count(r.rows), o.port,
               format_duration(r.wall));
    for (const auto& [label, text] : machine->summary()) fmt::print("; {}: {}", label, text);
    fmt::print("\n");
    if (!r.failure.empty()) {
      fmt::print(stderr, "{}: {} after line {}; all motors stopped\n", o.port, r.failure,
                 r.last_line);
      return kExitDevice;
    }
    if (r.interrupted) {
      fmt::print(stderr, "{}: interrupted after line {}; all motors stopped (β = 128)\n", o.csv,
                 r.last_line);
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

}  // namespace mmprint::host
