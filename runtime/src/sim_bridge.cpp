#include "mmprint/runtime/sim_bridge.hpp"

#include <fmt/format.h>

#include "mmprint/avr/firmware_bridge.hpp"
#include "mmprint/sim/bridge_sim.hpp"

namespace mmprint::runtime {

std::unique_ptr<sim::SimulatedBridge> make_sim_bridge(const Config& config,
                                                      const std::string& firmware) {
  if (firmware.empty()) return std::make_unique<sim::BridgeSim>(config);
  return std::make_unique<avr::FirmwareBridge>(config, firmware);
}

std::string no_bridge_message(const drivers::LinkHealth& h, double seconds) {
  if (!h.last_error.empty()) return h.last_error;
  return fmt::format(
      "no answer from a bridge within {:.0f} s ({} good frames, {} bad came back): is the "
      "mmprint bridge firmware on it, at 115200 baud?",
      seconds, h.frames.frames, h.frames.bad_crc + h.frames.malformed + h.frames.overlong);
}

}  // namespace mmprint::runtime
