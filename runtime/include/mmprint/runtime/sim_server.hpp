// `mmprint sim`: the simulated robot as a bridge on a pseudo-terminal, in real time — the
// bridge's logic (or the firmware's image in an emulated AVR) on the simulated MD25 boards,
// its cameras served as MJPEG streams, its true state logged.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mmprint/core/config.hpp"
#include "mmprint/runtime/cameras.hpp"
#include "mmprint/runtime/number_csv.hpp"
#include "mmprint/runtime/operator.hpp"
#include "mmprint/sim/pty.hpp"
#include "mmprint/sim/simulated_bridge.hpp"

namespace mmprint::runtime {

struct SimServerOptions {
  std::string pty_link;   // where the pseudo-terminal's slave is linked
  std::string firmware;   // the bridge is this firmware image in an emulated AVR ("": compiled in)
  std::string truth_log;  // the true state at the control rate (T.csv), or none
  double seconds = 0;     // stop after this much simulated time (0: when stopped)
  std::vector<std::string> inputs;  // the files the run reads, which the truth log may not replace
};

struct SimServerReport {
  double time = 0;              // [s] simulated
  std::string bridge, cameras;  // their closing accounts
  std::uint64_t overruns = 0;   // times the machine fell behind real time
};

class SimServer {
 public:
  // The pseudo-terminal and the bridge (`cameras`, already serving, or none: made first, so
  // that a port in use stops the server before its link appears). Throws DeviceError.
  SimServer(const Config& config, const SimServerOptions& options,
            std::unique_ptr<CameraStreams> cameras);

  const std::string& pty() const { return pty_.slave_name(); }
  // The cameras' streams' URLs (0 left, 1 right); none without them.
  std::optional<std::string> camera_url(int camera) const;

  // Serves in real time until the operator interrupts it (or its seconds are up). Each of
  // `resets()` presses the bridge's reset; `status(t, activity)` is called five times a second.
  SimServerReport run(const Operator& op, const std::function<int()>& resets,
                      const std::function<void(double, const std::string&)>& status,
                      const std::function<void(double)>& reset_done);

 private:
  const Config& config_;
  SimServerOptions options_;
  std::unique_ptr<CameraStreams> cameras_;
  sim::Pty pty_;
  std::unique_ptr<sim::SimulatedBridge> bridge_;
  std::optional<NumberCsv> truth_;
};

}  // namespace mmprint::runtime
