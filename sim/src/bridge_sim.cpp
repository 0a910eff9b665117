#include "mmprint/sim/bridge_sim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "mmprint/core/text.hpp"

namespace mmprint::sim {

namespace {
protocol::BridgeSetup setup() {
  protocol::BridgeSetup s;
  for (int i = 0; i < 3; ++i) s.firmware[i] = protocol::kFirmwareVersion[i];
  return s;
}
}  // namespace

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

void BridgeSim::Stepper::add_steps(std::int16_t steps, std::uint16_t period_ms) {
  due_ = std::clamp(due_ + steps, -32767, 32767);
  period_ = std::max<int>(period_ms, 1) * (protocol::kMaxExtruderRate / 1000);
  add_ = std::min(std::abs(due_), period_);
  if (accumulator_ >= period_) accumulator_ = 0;
}

int BridgeSim::Stepper::ms() {
  constexpr int kTick = protocol::kMaxExtruderRate;  // [Hz]
  int steps = 0;
  for (int tick = 0; tick < kTick / 1000 && due_ != 0; ++tick) {
    accumulator_ += add_;
    if (accumulator_ >= period_) {
      accumulator_ -= period_;
      const int step = due_ > 0 ? 1 : -1;
      steps += step;
      due_ -= step;
    }
  }
  return steps;
}

BridgeSim::BridgeSim(const Config& config) : SimulatedBridge(config), bus_(robot_) {
  core_.emplace(bus_, setup(), &stepper_);
  core_->start(0, protocol::kResetPowerOn);
}

void BridgeSim::restart() {
  const protocol::BridgeStats& s = core_->stats();
  before_.commands += s.commands;
  before_.watchdog_stops += s.watchdog_stops;
  core_.emplace(bus_, setup(), &stepper_);
  core_->start(now_ms(), protocol::kResetPowerOn);
}

void BridgeSim::run_ms(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) {
  const std::uint32_t now = now_ms();
  for (const std::uint8_t b : in) core_->receive(b, now);
  core_->tick(now);
  std::uint8_t frame[protocol::kMaxFrame];
  while (const std::uint8_t n = core_->transmit(frame, now))
    out.insert(out.end(), frame, frame + n);
  extruder_steps_ += stepper_.ms();
}

std::string BridgeSim::activity() const {
  return fmt::format("{} commands, {} watchdog stops", before_.commands + core_->stats().commands,
                     before_.watchdog_stops + core_->stats().watchdog_stops);
}

std::string BridgeSim::summary() const {
  const protocol::FrameDecoder::Counters& f = core_->decoder().counters();
  return fmt::format(
      "{} commands applied, {} watchdog stops, {} frames ({} bad), extruder at {} "
      "steps{}",
      before_.commands + core_->stats().commands,
      before_.watchdog_stops + core_->stats().watchdog_stops, f.frames,
      f.bad_crc + f.malformed + f.overlong, format_signed_count(extruder_steps()),
      resets() ? fmt::format(", {} resets", resets()) : std::string());
}

}  // namespace mmprint::sim
