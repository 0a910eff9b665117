// The commands on the bridge link (issue 6): the simulated bridge on a pseudo-terminal, and a
// dry-run's bytes streamed to a bridge.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/drivers/bridge_link.hpp"

namespace mmprint::sim {
class SimulatedBridge;
}

namespace mmprint::host {

// The simulator's bridge: the bridge's logic compiled in (`firmware` empty), or the firmware
// image `firmware` (an AVR ELF) in an emulated AVR. Throws DeviceError naming the image when
// it cannot run it (or when mmprint was built without simavr).
std::unique_ptr<sim::SimulatedBridge> make_sim_bridge(const Config& config,
                                                      const std::string& firmware);

struct SimOptions {
  std::string pty_link;  // --pty-link PATH: where the pseudo-terminal's slave is linked
  std::string config;
  std::string truth_log;  // --truth-log T.csv: the true state at the control rate
  double seconds = 0;     // --seconds: stop after this much simulated time (0: when stopped)
  std::string firmware;   // --firmware ELF: the bridge is this image in an emulated AVR
  bool no_cameras = false;  // --no-cameras: no MJPEG streams of the simulated cameras
  bool quiet = false;
};
// Serves the protocol on the pseudo-terminal in real time until SIGINT/SIGTERM (or --seconds);
// SIGUSR1 resets the bridge. With vision.enabled and sim.camera.stream_port, the cameras'
// MJPEG streams too (in mmprint-vision: the command hands itself over).
int run_sim(const SimOptions& options);

struct ReplayOptions {
  std::string csv;   // a dry-run's trajectory CSV
  std::string port;  // --port DEV
  std::string config;
  unsigned baud = 115200;
  unsigned watchdog_ms = 200;
  bool quiet = false;
};
// Streams the CSV's five bytes per row to the bridge at the rows' times (open loop), with the
// extruder's rate that follows its e column.
int run_replay(const ReplayOptions& options);

// The print head's extruder over the link: the steps of each command, from where the plan's
// E should be when the next command comes — integers, so the bridge's steps follow E to the
// step, whatever the commands' timing.
class ExtruderSteps {
 public:
  // `steps_per_m`: print_head.extruder_steps; `e_start`: [m] of filament at the start.
  ExtruderSteps(double steps_per_m, double e_start)
      : per_m_(steps_per_m), sent_(std::llround(e_start * steps_per_m)) {}
  // The steps that bring the extruder to `e_next` [m] by the next command.
  std::int16_t to(double e_next) {
    const std::int64_t steps =
        std::clamp<std::int64_t>(std::llround(e_next * per_m_) - sent_, -32767, 32767);
    sent_ += steps;
    return static_cast<std::int16_t>(steps);
  }

 private:
  double per_m_;
  std::int64_t sent_;  // [steps]
};

// Why a bridge did not answer within `seconds`, in words.
std::string no_bridge_message(const drivers::LinkHealth& health, double seconds);

// Waits until the bridge has answered (or throws DeviceError naming `port` and why not).
void connect_or_throw(drivers::BridgeLink& link, const std::string& port, double timeout_s = 3.0);

}  // namespace mmprint::host
