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
  // The extruder's stepper as the firmware drives it: the n steps due spread over the command
  // period's P ticks of 20 kHz (each tick adds n to an accumulator, a step each time it
  // passes P), until none is due.
  class Stepper : public protocol::Extruder {
   public:
    void add_steps(std::int16_t steps, std::uint16_t period_ms) override;
    std::int16_t stop() override {
      const int due = due_;
      due_ = 0, add_ = 0;
      return static_cast<std::int16_t>(due);
    }
    int ms();  // the steps of one millisecond (signed)

   private:
    int due_ = 0, add_ = 0, period_ = 200;
    int accumulator_ = 0;
  };
  void run_ms(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) override;
  void restart() override;

  Bus bus_;
  Stepper stepper_;
  std::optional<protocol::BridgeCore> core_;
  protocol::BridgeStats before_{};  // what the cores before the last reset did
};

}  // namespace mmprint::sim
