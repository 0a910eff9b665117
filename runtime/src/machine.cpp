#include "mmprint/runtime/machine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "mmprint/core/error.hpp"
#include "mmprint/core/text.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/drivers/serial_link.hpp"
#include "mmprint/runtime/sim_bridge.hpp"
#include "mmprint/sim/pty.hpp"
#include "mmprint/sim/sim_device.hpp"

namespace mmprint::runtime {

namespace {

using Clock = std::chrono::steady_clock;

TrueState truth_of(const sim::Robot& robot) {
  return {robot.time(), robot.q(), robot.nozzle(), std::nullopt};
}

// The plant in process, behind the device seam: time passes when the loop ends a period.
class SimMachine final : public Machine {
 public:
  SimMachine(const Config& config, bool fast)
      : device_(config), fast_(fast), per_m_(config.print_head.extruder_steps) {}
  void connect(const drivers::BoardSettings& s, drivers::Telemetry* first) override {
    device_.configure(s);
    if (first) device_.read(*first);
    start_ = Clock::now();
  }
  void write(const drivers::MotorCommand& c) override {
    device_.write(c);
    extruder_ += c.extruder;  // an ideal stepper: every step sent is taken
  }
  bool read(drivers::Telemetry& t) override { return device_.read(t); }
  void end_period(double T) override {
    if (!fast_)  // paced: this period ends T after the last one, on the wall clock
      std::this_thread::sleep_until(start_ + std::chrono::duration<double>(device_.time() + T));
    device_.advance(T);
  }
  double time() const override { return device_.time(); }
  std::optional<TrueState> truth() const override {
    TrueState s = truth_of(device_.robot());
    s.extruded = static_cast<double>(extruder_) / per_m_;
    return s;
  }
  void stop(bool) override { device_.stop(); }
  void emergency_stop() override { device_.stop(); }
  bool settle() override {
    device_.advance(0.5);  // the boards ramp every motor down, then stop
    return true;
  }
  std::string name() const override { return "the simulated robot"; }

 private:
  sim::SimDevice device_;
  bool fast_;
  double per_m_;              // [steps/m] print_head.extruder_steps
  std::int64_t extruder_ = 0;  // [steps] sent since the start
  Clock::time_point start_ = Clock::now();
};

// A robot behind the bridge link: the serial port, the session, its health.
class LinkMachine : public Machine {
 public:
  void connect(const drivers::BoardSettings& s, drivers::Telemetry* first) override {
    link_.configure(s);
    if (!first) {
      started();
      return;
    }
    // The bridge answers a command with its encoders: a stop first, for the loop's start —
    // again every 100 ms until an answer comes (an answer is a datagram, and may be lost).
    auto asked = Clock::now() - std::chrono::seconds(1);
    wait_for(
        [&] {
          if (link_.read(*first)) return true;
          if (Clock::now() - asked > std::chrono::milliseconds(100)) {
            link_.write(drivers::MotorCommand{});
            asked = Clock::now();
          }
          return false;
        },
        "the bridge sent no encoder reading");
    started();
  }
  void write(const drivers::MotorCommand& c) override { link_.write(c); }
  bool read(drivers::Telemetry& t) override { return link_.read(t); }
  std::string failure() const override {
    const drivers::LinkHealth h = link_.health();
    if (h.bridge_restarts > 0)
      return "the bridge restarted (power? a reset?) and stopped every motor";
    if (h.lost)
      return fmt::format("the link to the bridge is lost: {}{}", h.lost_why,
                         serial_->open() ? "" : " (the port closed)");
    return {};
  }
  void stop(bool at_once) override {
    if (at_once)
      link_.stop();
    else
      link_.write(drivers::MotorCommand{});  // behind the last command: none is dropped
  }
  void emergency_stop() override { link_.emergency_stop(); }
  std::string bridge() const override {
    const drivers::LinkHealth h = link_.health();
    if (!h.bridge) return {};
    return fmt::format("bridge firmware {}.{}.{}, {}", h.bridge->firmware[0], h.bridge->firmware[1],
                       h.bridge->firmware[2],
                       h.bridge->boards_found == 7
                           ? std::string("all three MD25 boards found")
                           : fmt::format("MD25 boards found: mask {:03b}", h.bridge->boards_found));
  }
  std::vector<std::pair<std::string, std::string>> summary() const override {
    const drivers::LinkHealth h = link_.health();
    return {{"link",
             fmt::format("{} commands sent, {} applied by the bridge (its count), {} replaced "
                         "waiting by newer ones; {} frames resent, {} bad frames dropped; "
                         "extruder at {} steps",
                         format_count(h.commands_sent), format_count(h.commands_applied),
                         format_count(h.commands_replaced), format_count(h.session.resent),
                         format_count(h.frames.bad_crc + h.frames.malformed + h.frames.overlong),
                         format_signed_count(h.extruder_steps))}};
  }

 protected:
  explicit LinkMachine(const Operator& op) : op_(op) {}
  // Opens the port and waits for the bridge's answer.
  void open(const std::string& port, unsigned baud, bool own_thread) {
    port_ = port;
    serial_.emplace(drivers::SerialOptions{port, baud, 250, own_thread}, link_, op_.note);
    wait_for([&] { return link_.connected(); }, "");
  }
  // Until `done` holds, doing what the machine does meanwhile (a simulator runs); 3 s at most.
  template <class Done>
  void wait_for(Done done, const std::string& what) {
    constexpr double kSeconds = 3;
    const auto until = Clock::now() + std::chrono::duration<double>(kSeconds);
    while (!done()) {
      if (Clock::now() > until || op_.interrupted())
        throw DeviceError(port_, what.empty() ? no_bridge_message(link_.health(), kSeconds) : what);
      idle();
    }
  }
  virtual void idle() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }
  virtual void started() {}

  const Operator& op_;
  std::string port_;
  drivers::BridgeLink link_;
  std::optional<drivers::SerialLink> serial_;
};

// A real bridge: periods end on the wall clock, each T after the one before.
class PortMachine final : public LinkMachine {
 public:
  PortMachine(const std::string& port, unsigned baud, const Operator& op) : LinkMachine(op) {
    open(port, baud, true);
  }
  void end_period(double T) override {
    due_ += T;
    std::this_thread::sleep_until(start_ + std::chrono::duration<double>(due_));
  }
  double time() const override { return due_; }
  bool settle() override { return link_.drain(1.0); }
  std::string name() const override { return "the bridge at " + port_; }

 private:
  void started() override { start_ = Clock::now(); }
  Clock::time_point start_ = Clock::now();
  double due_ = 0;  // [s] since the start, when the current period ends
};

// The simulated bridge behind a pseudo-terminal, the host on the real serial stack (Asio, the
// session, the codec): what `print --sim` runs in real time. The simulator advances in step
// with the control loop — each period, once the period's command has crossed the line — so
// that it runs as fast as both sides allow, or paced to the wall clock.
class PtySimMachine final : public LinkMachine {
 public:
  PtySimMachine(const Config& config, bool fast, const std::string& firmware, const Operator& op)
      : LinkMachine(op),
        pty_(""),
        bridge_(make_sim_bridge(config, firmware)),
        fast_(fast),
        extruder_steps_(config.print_head.extruder_steps),
        firmware_(firmware) {
    open(pty_.slave_name(), 115200, false);  // the host's I/O in this thread, in step
  }
  ~PtySimMachine() override { serial_.reset(); }  // the port closes before its far end
  void end_period(double T) override {
    // The period's command must reach the bridge before the robot moves on: a real link's
    // bytes take no simulated time to cross (the configured latency is the bridge's).
    const std::uint64_t before = bridge_->data_frames_in();
    const auto until = Clock::now() + std::chrono::milliseconds(50);
    while (bridge_->data_frames_in() == before && Clock::now() < until) {
      serial_->poll();
      take();
    }
    const int ms = std::max(1, static_cast<int>(std::lround(T * 1e3)));
    for (int k = 0; k < ms; ++k) {
      take();
      pty_.write(bridge_->advance(1));
      serial_->poll();
    }
    // The bridge's answer (its encoders) back on the host's side before the next period.
    const auto answer = Clock::now() + std::chrono::milliseconds(20);
    while (!link_.fresh() && Clock::now() < answer) serial_->poll();
    if (!fast_)
      std::this_thread::sleep_until(start_ +
                                    std::chrono::duration<double>(bridge_->time() - sim_start_));
  }
  double time() const override { return bridge_->time() - sim_start_; }
  std::optional<TrueState> truth() const override {
    TrueState s = truth_of(bridge_->robot());
    s.extruded = static_cast<double>(bridge_->extruder_steps()) / extruder_steps_;
    return s;
  }
  bool settle() override {
    for (int k = 0; k < 500; ++k) {
      serial_->poll();
      take();
      pty_.write(bridge_->advance(1));
    }
    return true;
  }
  std::string name() const override { return "the simulated robot"; }
  // The link's figures and the simulated bridge's own account (the firmware's load …), where
  // the firmware's image runs: the bridge compiled in has no figures of its own to show.
  std::vector<std::pair<std::string, std::string>> summary() const override {
    if (firmware_.empty()) return {};
    auto lines = LinkMachine::summary();
    lines.emplace_back("bridge", bridge_->summary());
    return lines;
  }

 private:
  void started() override {
    start_ = Clock::now();
    sim_start_ = bridge_->time();
  }
  void take() {
    std::uint8_t in[512];
    for (std::size_t n; (n = pty_.read(in, sizeof in)) > 0;) bridge_->receive(in, n);
  }
  // While the host connects, the simulator runs.
  void idle() override {
    serial_->poll();
    take();
    pty_.write(bridge_->advance(1));
    serial_->poll();
  }

  sim::Pty pty_;
  std::unique_ptr<sim::SimulatedBridge> bridge_;
  bool fast_;
  double extruder_steps_;  // [1/m]
  std::string firmware_;
  Clock::time_point start_ = Clock::now();
  double sim_start_ = 0;
};

}  // namespace

std::unique_ptr<Machine> make_machine(const Config& config, const MachineOptions& o,
                                      const Operator& op) {
  switch (o.kind) {
    case MachineOptions::Kind::simulated:
      return std::make_unique<SimMachine>(config, o.fast);
    case MachineOptions::Kind::simulated_link:
      return std::make_unique<PtySimMachine>(config, o.fast, o.firmware, op);
    case MachineOptions::Kind::port:
      break;
  }
  return std::make_unique<PortMachine>(o.port, o.baud, op);
}

}  // namespace mmprint::runtime
