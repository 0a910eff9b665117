// The simulated bridge: the firmware's own logic (protocol::BridgeCore) driving the simulated
// robot's three MD25 boards at their registers, byte stream in, byte stream out — what
// `mmprint sim --pty-link` serves on a pseudo-terminal and what the tests talk to directly.
// Time is the simulation's: every advance() moves the robot and the bridge's millisecond
// clock together. Bytes from the host reach the bridge `sim.link.latency` later (USB's
// frames, the bridge's loop), rounded to the millisecond.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/protocol/bridge_core.hpp"
#include "mmprint/sim/robot.hpp"

namespace mmprint::sim {

class BridgeSim {
 public:
  // The firmware version the simulated bridge reports.
  static constexpr std::uint8_t kFirmware[3] = {0, 6, 0};

  explicit BridgeSim(const Config& config);

  // Bytes from the host.
  void receive(const std::uint8_t* data, std::size_t n);
  // Advances robot and bridge by `ms` milliseconds; returns the bytes the bridge sends meanwhile.
  std::vector<std::uint8_t> advance(int ms);

  const Robot& robot() const { return robot_; }
  double time() const { return robot_.time(); }  // [s]
  const protocol::BridgeCore& core() const { return core_; }
  std::uint32_t now_ms() const { return now_ms_; }
  // Data frames received so far (counted on arrival, before the latency delays them).
  std::uint64_t data_frames_in() const { return data_frames_in_; }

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
  Robot robot_;
  Bus bus_;
  protocol::BridgeCore core_;
  std::uint32_t now_ms_ = 0;
  std::uint32_t latency_ms_;
  protocol::FrameDecoder arrivals_;  // only to count what arrives
  std::uint64_t data_frames_in_ = 0;
  std::deque<std::pair<std::uint32_t, std::uint8_t>> inbound_;  // (due ms, byte)
};

}  // namespace mmprint::sim
