#include "mmprint/sim/sim_device.hpp"

namespace mmprint::sim {

namespace {
// Where each motor sits: (board, motor on it); the boards' speed registers are 0 and 1, the
// encoders' first bytes 2 and 6, the currents 11 and 12.
constexpr int kWhere[drivers::kMotors][2] = {{0, 0}, {0, 1}, {1, 0}, {2, 0}, {2, 1}};
}  // namespace

SimDevice::SimDevice(const Config& config) : robot_(config), latency_(config.sim.link.latency) {}

void SimDevice::configure(const drivers::BoardSettings& s) {
  for (int b = 0; b < Robot::kBoards; ++b) {
    Md25& m = robot_.board(b);
    m.write(15, 0);  // mode 0: offset binary
    m.write(14, s.acceleration);
    m.write(16, s.regulation ? 0x31 : 0x30);
    m.write(16, s.timeout ? 0x33 : 0x32);
  }
}

void SimDevice::write(const drivers::MotorCommand& c) {
  pending_.emplace_back(robot_.time() + latency_, c);
}

void SimDevice::apply(const drivers::MotorCommand& c) {
  for (int i = 0; i < drivers::kMotors; ++i)
    robot_.board(kWhere[i][0]).write(kWhere[i][1], c.beta[static_cast<std::size_t>(i)]);
}

void SimDevice::stop() {
  pending_.clear();
  apply(drivers::MotorCommand{});
}

bool SimDevice::read(drivers::Telemetry& t) {
  if (robot_.time() <= last_read_) return false;
  last_read_ = robot_.time();
  t.time = robot_.time();
  for (int i = 0; i < drivers::kMotors; ++i) {
    Md25& m = robot_.board(kWhere[i][0]);
    const int first = kWhere[i][1] == 0 ? 2 : 6;
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | m.read(first + k);  // highest byte first
    t.encoders[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(v);
    t.currents[static_cast<std::size_t>(i)] = m.read(kWhere[i][1] == 0 ? 11 : 12) / 10.0;
  }
  t.battery = robot_.board(0).read(10) / 10.0;
  return true;
}

void SimDevice::advance(double dt) {
  const double end = robot_.time() + dt;
  while (robot_.time() < end - 1e-12) {
    while (!pending_.empty() && pending_.front().first <= robot_.time() + 1e-12) {
      apply(pending_.front().second);
      pending_.pop_front();
    }
    double h = std::min(Robot::kStep, end - robot_.time());
    if (!pending_.empty()) h = std::min(h, std::max(1e-6, pending_.front().first - robot_.time()));
    robot_.advance(h);
  }
}

}  // namespace mmprint::sim
