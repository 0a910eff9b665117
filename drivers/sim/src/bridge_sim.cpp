#include "mmprint/sim/bridge_sim.hpp"

#include <cmath>

namespace mmprint::sim {

bool BridgeSim::Bus::write(std::uint8_t board, std::uint8_t reg, const std::uint8_t* d,
                           std::uint8_t n) {
  if (board >= Robot::kBoards || reg + n > Md25::kRegisters) return false;
  for (std::uint8_t i = 0; i < n; ++i) robot_.board(board).write(reg + i, d[i]);
  return true;
}

bool BridgeSim::Bus::read(std::uint8_t board, std::uint8_t reg, std::uint8_t* d, std::uint8_t n) {
  if (board >= Robot::kBoards || reg + n > Md25::kRegisters) return false;
  for (std::uint8_t i = 0; i < n; ++i) d[i] = robot_.board(board).read(reg + i);
  return true;
}

BridgeSim::BridgeSim(const Config& config)
    : robot_(config),
      bus_(robot_),
      core_(bus_,
            [] {
              protocol::BridgeSetup s;
              for (int i = 0; i < 3; ++i) s.firmware[i] = kFirmware[i];
              return s;
            }()),
      latency_ms_(static_cast<std::uint32_t>(std::lround(config.sim.link.latency * 1e3))) {
  core_.start(0, protocol::kResetPowerOn);
}

void BridgeSim::receive(const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    inbound_.emplace_back(now_ms_ + latency_ms_, data[i]);
    if (arrivals_.push(data[i]) && arrivals_.frame().kind == protocol::FrameKind::data)
      ++data_frames_in_;
  }
}

std::vector<std::uint8_t> BridgeSim::advance(int ms) {
  std::vector<std::uint8_t> out;
  std::uint8_t frame[protocol::kMaxFrame];
  for (int k = 0; k < ms; ++k) {
    while (!inbound_.empty() && inbound_.front().first <= now_ms_) {
      core_.receive(inbound_.front().second, now_ms_);
      inbound_.pop_front();
    }
    core_.tick(now_ms_);
    while (const std::uint8_t n = core_.transmit(frame, now_ms_))
      out.insert(out.end(), frame, frame + n);
    robot_.advance(Robot::kStep);
    ++now_ms_;
  }
  return out;
}

}  // namespace mmprint::sim
