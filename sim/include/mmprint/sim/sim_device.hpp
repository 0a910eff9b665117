// The simulated robot behind the drivers::Device seam, as the bridge would present it: the
// host's bytes reach the MD25 registers after the link's latency (sim.link.latency: USB,
// the bridge's loop, I2C), the encoders are read from the registers. Time passes only when
// the caller advances it, so a print runs as fast as the CPU allows or paced to the wall clock.
#pragma once

#include <deque>
#include <utility>

#include "mmprint/drivers/device.hpp"
#include "mmprint/sim/robot.hpp"

namespace mmprint::sim {

class SimDevice : public drivers::Device {
 public:
  explicit SimDevice(const Config& config);

  void configure(const drivers::BoardSettings& settings) override;
  void write(const drivers::MotorCommand& command) override;
  bool read(drivers::Telemetry& telemetry) override;
  void stop() override;

  void advance(double dt);  // [s] of simulated time
  double time() const { return robot_.time(); }
  const Robot& robot() const { return robot_; }

 private:
  void apply(const drivers::MotorCommand& command);
  Robot robot_;
  double latency_;
  std::deque<std::pair<double, drivers::MotorCommand>> pending_;  // (due time, command)
  double last_read_ = -1;
};

}  // namespace mmprint::sim
