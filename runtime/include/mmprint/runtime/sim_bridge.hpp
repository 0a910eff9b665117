// The simulator's bridges, and what the runtime says of a bridge that does not answer.
#pragma once

#include <memory>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/sim/simulated_bridge.hpp"

namespace mmprint::runtime {

// The simulator's bridge: the bridge's logic compiled in (`firmware` empty), or the firmware
// image `firmware` (an AVR ELF) in an emulated AVR. Throws DeviceError naming the image when
// it cannot run it.
std::unique_ptr<sim::SimulatedBridge> make_sim_bridge(const Config& config,
                                                      const std::string& firmware);

// Why a bridge did not answer within `seconds`, in words.
std::string no_bridge_message(const drivers::LinkHealth& health, double seconds);

}  // namespace mmprint::runtime
