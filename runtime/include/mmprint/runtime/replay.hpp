// A dry run's bytes fed to a machine as recorded: each row's five bytes at the row's time,
// and the extruder's steps that bring it to the next row's e by then — open loop, no
// feedback — each exactly once, then every motor to stop.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/machine.hpp"
#include "mmprint/runtime/operator.hpp"

namespace mmprint::runtime {

struct ReplayReport {
  std::uint64_t rows = 0, last_line = 0;
  double wall = 0;           // [s]
  bool interrupted = false;  // by the operator: every motor stopped at once
  std::string failure;       // the machine's, when it could not go on ("" if it could)
};

// The whole CSV is checked before the machine is connected: a row that is not one of a dry
// run's (a time that does not advance or leaves a gap longer than the bridge's watchdog, a
// byte out of range, filament beyond a kilometre or more steps than a command carries)
// throws InputError naming its line, and nothing moves. Throws DeviceError when the machine
// cannot be set up or does not acknowledge the last commands.
ReplayReport replay(
    const std::string& csv, Machine& machine, const Config& config, const Operator& op,
    const std::function<void(std::uint64_t bytes, std::uint64_t line)>& progress = nullptr);

}  // namespace mmprint::runtime
