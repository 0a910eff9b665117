// The simulated bridge with the firmware's logic (protocol::BridgeCore) compiled into the
// host, driving the simulated robot's three MD25 boards at their registers — what
// `mmprint sim --pty-link` serves by default and what the tests talk to directly. Its loop
// runs once a millisecond, as the firmware's does at the least.
#pragma once

#include <cstdint>
#include <optional>

#include "mmprint/protocol/bridge_core.hpp"
#include "mmprint/sim/simulated_bridge.hpp"

namespace mmprint::sim {

class BridgeSim : public SimulatedBridge {
 public:
  // The firmware version the simulated bridge reports.
  static constexpr std::uint8_t kFirmware[3] = {0, 7, 0};

  explicit BridgeSim(const Config& config);

  const protocol::BridgeCore& core() const { return *core_; }
  std::string activity() const override;
  std::string summary() const override;

 private:
  class Bus : public protocol::Md25Bus {
   public:
    explicit Bus(Robot& r) : robot_(r) {}
    bool write(std::uint8_t board, std::uint8_t reg, const std::uint8_t* d,
               std::uint8_t n) override;
    bool read(std::uint8_t board, std::uint8_t reg, std::uint8_t* d, std::uint8_t n) override;

   private:
    Robot& robot_;
  };
  // The extruder's stepper as the firmware drives it: a 20-kHz tick adding the rate to an
  // accumulator, a step each time it passes 20 000.
  class Stepper : public protocol::Extruder {
   public:
    void set_rate(std::int16_t steps_per_s) override { rate_ = steps_per_s; }
    int ms();  // the steps of one millisecond (signed)

   private:
    std::int16_t rate_ = 0;
    std::uint16_t accumulator_ = 0;
  };
  void run_ms(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) override;
  void restart() override;

  Bus bus_;
  Stepper stepper_;
  std::optional<protocol::BridgeCore> core_;
  protocol::BridgeStats before_{};  // what the cores before the last reset did
};

}  // namespace mmprint::sim
