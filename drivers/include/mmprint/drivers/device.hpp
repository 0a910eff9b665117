// The seam between the host's control loop and the robot: what the bridge (the Arduino with
// its three MD25 boards) takes and gives, whether it is the real one behind the serial link or
// the simulator in process. Motor order everywhere: left wheel, right wheel, revolute joint,
// vertical leadscrew, horizontal leadscrew (control::Motor, the CSV's beta_* columns).
#pragma once

#include <array>
#include <cstdint>

namespace mmprint::drivers {

constexpr int kMotors = 5;

struct MotorCommand {
  std::array<std::uint8_t, kMotors> beta{128, 128, 128, 128, 128};  // MD25 mode 0 bytes
  std::int16_t extruder = 0;  // [steps] the print head's extruder makes by the next command
};

struct Telemetry {
  double time = 0;                                  // [s] device clock at the encoders' reading
  std::array<std::int32_t, kMotors> encoders{};     // counts (the MD25's 32-bit registers)
  double battery = 0;                               // [V]
  std::array<double, kMotors> currents{};           // [A]
};

// The boards' settings the host asks for when it connects.
struct BoardSettings {
  std::uint8_t acceleration = 10;  // MD25 register 14: 1 (slowest) … 10
  bool regulation = true;          // the MD25's encoder speed regulation
  bool timeout = true;             // the MD25's 2-s stop without communication
};

class Device {
 public:
  virtual ~Device() = default;
  virtual void configure(const BoardSettings& settings) = 0;
  // Never blocks: the command goes out as soon as the link allows.
  virtual void write(const MotorCommand& command) = 0;
  // The latest telemetry; false if there is none newer than the last read.
  virtual bool read(Telemetry& telemetry) = 0;
  // All motors to stop (β = 128) now.
  virtual void stop() = 0;
};

}  // namespace mmprint::drivers
