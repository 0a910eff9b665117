#include "mmprint/sim/simulated_bridge.hpp"

#include <cmath>

namespace mmprint::sim {

SimulatedBridge::SimulatedBridge(const Config& config)
    : robot_(config),
      latency_ms_(static_cast<std::uint32_t>(std::lround(config.sim.link.latency * 1e3))) {}

void SimulatedBridge::receive(const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    inbound_.emplace_back(now_ms_ + latency_ms_, data[i]);
    if (arrivals_.push(data[i]) && arrivals_.frame().kind == protocol::FrameKind::data)
      ++data_frames_in_;
  }
}

std::vector<std::uint8_t> SimulatedBridge::advance(int ms) {
  std::vector<std::uint8_t> out;
  for (int k = 0; k < ms; ++k) {
    due_.clear();
    while (!inbound_.empty() && inbound_.front().first <= now_ms_) {
      due_.push_back(inbound_.front().second);
      inbound_.pop_front();
    }
    run_ms(due_, out);
    robot_.advance(Robot::kStep);
    ++now_ms_;
  }
  return out;
}

void SimulatedBridge::reset() {
  inbound_.clear();
  ++resets_;
  restart();
}

}  // namespace mmprint::sim
