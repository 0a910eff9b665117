// What a command drives: the robot's bridge — a real one behind a serial port, or the
// simulated plant (in process, or behind a pseudo-terminal and the host's real serial stack)
// — with the clock its control periods run on. Bytes and counts cross this seam
// (drivers::Device's MotorCommand and Telemetry); drivers::Md25Interface turns them into
// joint space on the runtime's side of it.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/drivers/device.hpp"
#include "mmprint/runtime/operator.hpp"

namespace mmprint::runtime {

// The simulated robot as it really is (a real robot has no such thing to show).
struct TrueState {
  double time = 0;                                                      // [s] since its start
  Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();  // the true q
  Eigen::Vector3d nozzle = Eigen::Vector3d::Zero();                     // [m] world
  // [m] of filament the print head's stepper has pushed, where the plant counts its steps
  // (the bridge's stepper over the link); none where the extruder follows the plan exactly.
  std::optional<double> extruded;
};

class Machine {
 public:
  virtual ~Machine() = default;

  // Sets the boards up and, given `first`, waits for their first reading (throws DeviceError
  // naming the port when none comes); the machine's clock starts there.
  virtual void connect(const drivers::BoardSettings& settings,
                       drivers::Telemetry* first = nullptr) = 0;
  // Never blocks: the command goes out as soon as the link allows.
  virtual void write(const drivers::MotorCommand& command) = 0;
  // The latest reading; false if there is none newer than the last one read.
  virtual bool read(drivers::Telemetry& telemetry) = 0;
  // Ends a control period of T [s]: the simulator advances by T (paced to the wall clock
  // unless it runs as fast as it can); a real robot's period ends on the wall clock.
  virtual void end_period(double T) = 0;
  virtual double time() const = 0;  // [s] since connect()

  virtual std::optional<TrueState> truth() const { return std::nullopt; }
  // Why the robot cannot go on ("" while it can).
  virtual std::string failure() const { return {}; }
  // The end of a run: every motor to stop — `at_once` dropping what is still queued (an
  // interruption, a failure), else after the last command.
  virtual void stop(bool at_once) = 0;
  // Every motor to stop at once, latched (M112, the operator's key).
  virtual void emergency_stop() = 0;
  // After stop(): until every motor has stopped and every command was acknowledged; false
  // if the bridge did not acknowledge them all in time.
  virtual bool settle() = 0;

  virtual std::string name() const = 0;  // "the simulated robot", "the bridge at /dev/ttyACM0"
  // The bridge that answered ("bridge firmware 0.8.0, all three MD25 boards found"; "" for
  // none).
  virtual std::string bridge() const { return {}; }
  // Lines for the summary, each with its label: the link's figures ("link"), the simulated
  // bridge's own account ("bridge").
  virtual std::vector<std::pair<std::string, std::string>> summary() const { return {}; }
};

struct MachineOptions {
  enum class Kind {
    simulated,       // the plant called in process behind the device seam
    simulated_link,  // the plant behind a pseudo-terminal, the host on its serial stack
    port,            // a bridge on a serial device
  };
  Kind kind = Kind::simulated;
  std::string port;      // port: the device (a real one, or `mmprint sim --pty-link`'s)
  bool fast = false;     // simulated: as fast as the CPU allows (else paced to the wall clock)
  std::string firmware;  // simulated_link: the bridge is this firmware image in an emulated AVR
  unsigned baud = 115200;
};

// The machine `options` names (the simulated ones from the configuration's sim: keys);
// throws DeviceError when a port cannot be opened or a firmware image cannot be run.
std::unique_ptr<Machine> make_machine(const Config& config, const MachineOptions& options,
                                      const Operator& op);

}  // namespace mmprint::runtime
