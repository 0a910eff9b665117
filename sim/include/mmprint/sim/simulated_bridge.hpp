// A simulated bridge: whatever answers the host's serial line in the simulator — the
// firmware's logic compiled into the host (BridgeSim) or the firmware's image running in an
// emulated AVR (avr::FirmwareBridge) — with the robot whose MD25 boards it drives. Byte
// stream in, byte stream out, in the simulation's time: every advance() moves the robot and
// the bridge's millisecond clock together. Bytes from the host reach the bridge
// `sim.link.latency` later (USB's frames), rounded to the millisecond.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/protocol/frame_codec.hpp"
#include "mmprint/sim/robot.hpp"

namespace mmprint::sim {

class SimulatedBridge {
 public:
  explicit SimulatedBridge(const Config& config);
  virtual ~SimulatedBridge() = default;
  SimulatedBridge(const SimulatedBridge&) = delete;
  SimulatedBridge& operator=(const SimulatedBridge&) = delete;

  // Bytes from the host.
  void receive(const std::uint8_t* data, std::size_t n);
  // Advances robot and bridge by `ms` milliseconds; returns the bytes the bridge sends meanwhile.
  std::vector<std::uint8_t> advance(int ms);
  // The bridge resets (its reset line, as the USB chip's DTR pulls it): what it was doing and
  // the bytes on their way to it are lost; it starts again and announces itself. The robot
  // and its boards are not reset (they have their own supply).
  void reset();

  const Robot& robot() const { return robot_; }
  double time() const { return robot_.time(); }  // [s]
  std::uint32_t now_ms() const { return now_ms_; }
  // Data frames received so far (counted on arrival, before the latency delays them).
  std::uint64_t data_frames_in() const { return data_frames_in_; }
  std::uint64_t resets() const { return resets_; }
  // The steps the print head's extruder has made since the start (> 0 pushes filament).
  std::int64_t extruder_steps() const { return extruder_steps_; }

  // One line on what the bridge has done so far (for a progress line), and the closing one.
  virtual std::string activity() const = 0;
  virtual std::string summary() const = 0;

 protected:
  // One millisecond of the bridge: `in` arrived at its UART in it; what it sends goes to `out`.
  // The robot advances after each such millisecond.
  virtual void run_ms(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) = 0;
  virtual void restart() = 0;
  Robot robot_;
  std::int64_t extruder_steps_ = 0;

 private:
  std::uint32_t now_ms_ = 0;
  std::uint32_t latency_ms_;
  protocol::FrameDecoder arrivals_;  // only to count what arrives
  std::uint64_t data_frames_in_ = 0, resets_ = 0;
  std::deque<std::pair<std::uint32_t, std::uint8_t>> inbound_;  // (due ms, byte)
  std::vector<std::uint8_t> due_;
};

}  // namespace mmprint::sim
