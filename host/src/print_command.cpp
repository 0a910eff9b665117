// mmprint print FILE --sim: the closed loop on the simulated robot. Per control period: the
// planned nozzle sample → the feed-forward (guide, IK: q_d, η_d) → the state estimate from the
// encoders → the controllers → five speed bytes → the device; the device's time advances by
// one period, paced to the wall clock unless --fast.
#include <fmt/format.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <thread>
#include <vector>

#include "mmprint/control/closed_loop.hpp"
#include "mmprint/control/feedforward.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/drivers/bridge_link.hpp"
#include "mmprint/drivers/serial_link.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/atomic_file.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/host/diagnostics.hpp"
#include "mmprint/host/joint_plan.hpp"
#include "mmprint/host/link.hpp"
#include "mmprint/host/print.hpp"
#include "mmprint/host/progress.hpp"
#include "mmprint/host/text.hpp"
#include "mmprint/host/trajectory_csv.hpp"
#include "mmprint/host/vision_hook.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "mmprint/protocol/messages.hpp"
#include "mmprint/sim/bridge_sim.hpp"
#include "mmprint/sim/pty.hpp"
#include "mmprint/sim/sim_device.hpp"
#include "number_csv.hpp"

namespace mmprint::host {

namespace {

// `print --sim` in real time: the simulated cameras as `mmprint sim` serves them (MJPEG on
// 127.0.0.1, a free port), read back through the capture code of a real robot's cameras —
// the same path as theirs. Each period gives the cameras the true pose and takes what they
// delivered.
class StreamedCameras : public PoseSource {
 public:
  StreamedCameras(const Config& config, const sim::Robot& truth) : truth_(truth) {
    Config served = config;
    served.sim.camera.stream_port = 0;  // any free port: never another sim's
    streams_ = served_cameras()(served);
    set_pose();  // the cameras run before the capture reads its first frames
    Config read = config;
    read.vision.left.source = streams_->url(0);
    read.vision.right.source = streams_->url(1);
    capture_ = captured_cameras()(read);
  }
  void poll(double now, const Eigen::Vector3d& estimate, std::vector<TimedPose>& out) override {
    set_pose();
    capture_->poll(now, estimate, out);
  }
  std::string summary() const override {
    const std::string url = streams_->url(0);
    return capture_->summary() + fmt::format(" (through {})", url.substr(0, url.rfind('/')));
  }

 private:
  void set_pose() {
    const sim::TrueQ& q = truth_.q();
    streams_->set_pose(Eigen::Vector3d(q[0], q[1], q[2]));
  }
  const sim::Robot& truth_;
  std::unique_ptr<CameraStreams> streams_;
  std::unique_ptr<PoseSource> capture_;
};

// The nozzle error's distribution in constant memory: exact RMS and maximum, the 95th
// percentile from 1-µm bins up to 20 mm (beyond: the last bin).
class ErrorStats {
 public:
  void add(double e) {
    ++n_;
    sum2_ += e * e;
    max_ = std::max(max_, e);
    bins_[std::min<std::size_t>(kBins - 1, static_cast<std::size_t>(e * 1e6))]++;
  }
  std::uint64_t count() const { return n_; }
  double rms() const { return n_ ? std::sqrt(sum2_ / static_cast<double>(n_)) : 0.0; }
  double max() const { return max_; }
  double p95() const {
    const auto want = static_cast<std::uint64_t>(std::ceil(0.95 * static_cast<double>(n_)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i)
      if ((seen += bins_[i]) >= want && want > 0) return (static_cast<double>(i) + 1) * 1e-6;
    return 0;
  }

 private:
  static constexpr std::size_t kBins = 20000;
  std::vector<std::uint64_t> bins_ = std::vector<std::uint64_t>(kBins, 0);
  std::uint64_t n_ = 0;
  double sum2_ = 0, max_ = 0;
};

// One planned control period: the nozzle and the joints the plan wants.
struct PlanPoint {
  double t = 0;
  std::uint64_t line = 0;
  Eigen::Vector3d nozzle = Eigen::Vector3d::Zero();  // [m] x_d
  double e = 0;                                      // [m] of filament, cumulative
  kinematics::Q q = kinematics::Q::Zero();           // q_d
  kinematics::Eta eta = kinematics::Eta::Zero();     // η_d over the period
};

// What the closed loop drives: the in-process simulator, or a bridge behind the serial link.
class Plant {
 public:
  virtual ~Plant() = default;
  virtual drivers::Device& device() = 0;
  // Ends a control period of T [s]: the simulator advances by T (paced to the wall clock
  // unless fast); a real robot's period ends on the wall clock.
  virtual void end_period(double T) = 0;
  virtual double time() const = 0;  // [s] since the start
  // The true robot, if this is the simulator.
  virtual const sim::Robot* truth() const { return nullptr; }
  // The filament the simulated print head has really pushed [m], if it is modelled (the
  // in-process simulator's extruder follows the plan exactly: none).
  virtual std::optional<double> extruded() const { return std::nullopt; }
  // After stop(): until every motor has stopped.
  virtual void settle() = 0;
  // Why the robot cannot go on ("" while it can).
  virtual std::string failure() const { return {}; }
  // Every motor to stop at once (M112, the operator's key).
  virtual void emergency_stop() { device().stop(); }
  // A line for the summary about the plant's link ("" if it has none).
  virtual std::string summary() const { return {}; }
  // The end of the print: every motor to stop — `at_once` (Ctrl-C, a failure) dropping what
  // is still queued, else after the last command.
  virtual void stop(bool at_once) {
    (void)at_once;
    device().stop();
  }
};

// The operator's keys while printing: the terminal in non-canonical mode, no echo, restored
// when done. Nothing if standard input is not a terminal (or carries the G-code).
class TerminalKeys {
 public:
  explicit TerminalKeys(bool wanted) {
    if (!wanted || !::isatty(STDIN_FILENO) || ::tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios t = saved_;
    t.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    active_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &t) == 0;
  }
  ~TerminalKeys() {
    if (active_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  TerminalKeys(const TerminalKeys&) = delete;
  TerminalKeys& operator=(const TerminalKeys&) = delete;
  bool active() const { return active_; }
  // The next key pressed, or −1.
  int poll() {
    if (!active_) return -1;
    unsigned char c = 0;
    return ::read(STDIN_FILENO, &c, 1) == 1 ? c : -1;
  }

 private:
  termios saved_{};
  bool active_ = false;
};

class SimPlant : public Plant {
 public:
  SimPlant(const Config& config, bool fast) : device_(config), fast_(fast) {}
  drivers::Device& device() override { return device_; }
  void end_period(double T) override {
    if (!fast_)  // paced: this period ends T after the last one, on the wall clock
      std::this_thread::sleep_until(start_ + std::chrono::duration<double>(device_.time() + T));
    device_.advance(T);
  }
  double time() const override { return device_.time(); }
  const sim::Robot* truth() const override { return &device_.robot(); }
  void settle() override { device_.advance(0.5); }  // the boards ramp down, then stop

 private:
  sim::SimDevice device_;
  bool fast_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// A robot behind the bridge link: the serial port, the session, its health.
class LinkPlant : public Plant {
 public:
  drivers::Device& device() override { return link_; }
  std::string failure() const override {
    const drivers::LinkHealth h = link_.health();
    if (h.bridge_restarts > 0)
      return "the bridge restarted (power? a reset?) and stopped every motor";
    if (h.overflow)
      return fmt::format("the link stopped taking commands ({} waiting; the line is gone{})",
                         h.queued, serial_->open() ? "" : ", the port closed");
    return {};
  }
  void stop(bool at_once) override {
    if (at_once)
      link_.stop();
    else
      link_.write(drivers::MotorCommand{});  // behind the last command: none is dropped
  }
  // The bridge answers a command with its encoders: a stop first, for the loop's start —
  // again every 100 ms until an answer comes (an answer is a datagram, and may be lost).
  virtual void first_reading(drivers::Telemetry& t) {
    auto asked = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    wait_for(
        [&] {
          if (link_.read(t)) return true;
          if (std::chrono::steady_clock::now() - asked > std::chrono::milliseconds(100)) {
            link_.write(drivers::MotorCommand{});
            asked = std::chrono::steady_clock::now();
          }
          return false;
        },
        "the bridge sent no encoder reading");
  }
  // The link's own figures, for the summary.
  std::string summary() const override {
    const drivers::LinkHealth h = link_.health();
    return fmt::format(
        "{} commands sent, {} applied by the bridge (its count); {} frames resent, "
        "{} bad frames dropped",
        format_count(h.commands_sent), format_count(h.commands_applied),
        format_count(h.session.resent),
        format_count(h.frames.bad_crc + h.frames.malformed + h.frames.overlong));
  }

 protected:
  // Opens the port and waits for the bridge's answer.
  void open(const std::string& port, bool quiet, bool own_thread = true) {
    port_ = port;
    serial_.emplace(drivers::SerialOptions{port, 115200, 250, own_thread}, link_,
                    [](const std::string& m) { fmt::print(stderr, "{}\n", m); });
    wait_for([&] { return link_.connected(); }, "");
    const drivers::LinkHealth h = link_.health();
    if (h.bridge && !quiet)
      fmt::print(stderr, "{}: bridge firmware {}.{}.{}, {}\n", port, h.bridge->firmware[0],
                 h.bridge->firmware[1], h.bridge->firmware[2],
                 h.bridge->boards_found == 7
                     ? std::string("all three MD25 boards found")
                     : fmt::format("MD25 boards found: mask {:03b}", h.bridge->boards_found));
  }
  // Until `done` holds, doing what the plant does meanwhile (a simulator runs); 3 s at most.
  template <class Done>
  void wait_for(Done done, const std::string& what) {
    constexpr double kSeconds = 3;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kSeconds);
    while (!done()) {
      if (std::chrono::steady_clock::now() > until || interrupted())
        throw DeviceError(port_, what.empty() ? no_bridge_message(link_.health(), kSeconds) : what);
      idle();
    }
  }
  virtual void idle() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

  std::string port_;
  drivers::BridgeLink link_;
  std::optional<drivers::SerialLink> serial_;
};

// A real bridge: periods end on the wall clock.
class PortPlant : public LinkPlant {
 public:
  PortPlant(const std::string& port, bool quiet) { open(port, quiet); }
  void first_reading(drivers::Telemetry& t) override {
    LinkPlant::first_reading(t);
    start_ = std::chrono::steady_clock::now();
  }
  void end_period(double T) override {
    ticks_ += 1;
    period_ = T;
    std::this_thread::sleep_until(start_ + std::chrono::duration<double>(ticks_ * T));
  }
  double time() const override { return ticks_ * period_; }
  void settle() override { link_.drain(1.0); }
  void emergency_stop() override { link_.emergency_stop(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double ticks_ = 0, period_ = 0.01;
};

// The simulated bridge behind a pseudo-terminal, the host on the real serial stack (Asio,
// the session, the codec): what `print --sim` runs. The simulator advances in step with the
// control loop — each period, once the period's command has crossed the line — so that
// --fast runs as fast as both sides allow and real time is paced to the wall clock.
class PtySimPlant : public LinkPlant {
 public:
  PtySimPlant(const Config& config, bool fast, const std::string& firmware)
      : pty_(""),
        bridge_(make_sim_bridge(config, firmware)),
        fast_(fast),
        extruder_steps_(config.print_head.extruder_steps) {
    open(pty_.slave_name(), true, false);  // the host's I/O in this thread, in step
  }
  ~PtySimPlant() override { serial_.reset(); }  // the port closes before its far end
  void first_reading(drivers::Telemetry& t) override {
    LinkPlant::first_reading(t);
    start_ = std::chrono::steady_clock::now();
    sim_start_ = bridge_->time();
  }
  void end_period(double T) override {
    // The period's command must reach the bridge before the robot moves on: a real link's
    // bytes take no simulated time to cross (the configured latency is the bridge's).
    const std::uint64_t before = bridge_->data_frames_in();
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    while (bridge_->data_frames_in() == before && std::chrono::steady_clock::now() < until) {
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
    const auto answer = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
    while (!link_.fresh() && std::chrono::steady_clock::now() < answer) serial_->poll();
    if (!fast_)
      std::this_thread::sleep_until(start_ +
                                    std::chrono::duration<double>(bridge_->time() - sim_start_));
  }
  double time() const override { return bridge_->time() - sim_start_; }
  const sim::Robot* truth() const override { return &bridge_->robot(); }
  std::optional<double> extruded() const override {
    return static_cast<double>(bridge_->extruder_steps()) / extruder_steps_;
  }
  // The link's figures and the simulated bridge's own account (the firmware's load …).
  std::string summary() const override {
    return LinkPlant::summary() + "\n  " + fmt::format("{:<15} ", "bridge") + bridge_->summary();
  }
  void settle() override {
    for (int k = 0; k < 500; ++k) {
      serial_->poll();
      take();
      pty_.write(bridge_->advance(1));
    }
  }

 private:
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
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double sim_start_ = 0;
};

// The closed loop on the simulated robot, fed one planned period at a time. It runs a period
// when it holds three (now, one on, two on: the controller leads by one).
class ClosedLoop {
 public:
  ClosedLoop(const Config& config, const PrintRun& run, bool every_period, Plant& plant)
      : every_(every_period),
        T_(1.0 / config.control.rate_hz),
        plant_(plant),
        device_(plant.device()),
        estimate_(config),
        controller_(config, run.thesis_method),
        model_(config.geometry),
        extruder_(config.print_head.extruder_steps, 0.0) {
    device_.configure(drivers::BoardSettings{});
    if (auto* link = dynamic_cast<LinkPlant*>(&plant_))
      link->first_reading(tel_);
    else
      device_.read(tel_);
    estimate_.reset(control::Feedforward::initial_q(config), tel_);
    if (run.vision) vision_ = run.vision(plant.truth());
    if (!run.truth_log.empty())
      truth_.emplace(run.truth_log, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e");
    if (!run.log.empty())
      log_.emplace(run.log,
                   "t,line,x_q,y_q,theta_q,rot_q,z_q,r_q,x_qd,y_qd,theta_qd,rot_qd,z_qd,r_qd,v,"
                   "omega,rot_dot,z_dot,r_dot,beta_left,beta_right,beta_rot,beta_z,beta_r,battery");
    wall_start_ = std::chrono::steady_clock::now();
  }

  // Takes the next planned period and runs every control period it completes.
  //
  // Pause and resume: the plan's clock advances by s·T each control period, and s ramps from
  // 1 to 0 (pause) or back (resume) in kRamp, so the nozzle slows to a stop along its path and
  // speeds up again, its acceleration v/kRamp (32 mm/s² from 16 mm/s: within the limits).
  // Unpaused, s = 1 and the periods are the plan's own, unchanged.
  void push(const PlanPoint& p) {
    buf_.push_back(p);
    for (;;) {
      controls();
      if (interrupted() || !plant_.failure().empty() || estop_) return;
      // Three points, s apart, must be there: now, one period on, two on.
      if (static_cast<double>(buf_.size()) < std::ceil(phase_ + 2 * s_) + 1 && s_ > 0) return;
      period(at(phase_), at(phase_ + s_), at(phase_ + 2 * s_));
      phase_ += s_;
      while (phase_ >= 1 && buf_.size() > 1) {
        phase_ -= 1;
        buf_.pop_front();
      }
    }
  }
  bool paused() const { return pause_ && s_ == 0; }
  bool pausing() const { return pause_; }
  bool emergency() const { return estop_; }
  // The operator's emergency stop (a key) or the file's M112: every motor stops at once.
  void emergency_stop() {
    estop_ = true;
    plant_.emergency_stop();
  }
  void set_keys(TerminalKeys* keys) { keys_ = keys; }

  // The last period (standing at the end), the stop, the logs; the report.
  PrintReport finish(bool interrupted) {
    if (!interrupted && !buf_.empty()) {
      // Standing at the end: the last point once more, so that it is reached.
      push(buf_.back());
    }
    rep_.interrupted = interrupted || estop_;
    // Stopping: the boards ramp every motor down (their acceleration register), then stop.
    plant_.stop(interrupted || estop_);
    plant_.settle();
    rep_.duration = plant_.time();
    rep_.link = plant_.summary();
    rep_.rms = err_.rms();
    rep_.p95 = err_.p95();
    rep_.max = err_.max();
    rep_.extruding_samples = err_.count();
    if (pose_n_ > 0) {
      rep_.pose_rms = std::sqrt(pose_sum2_ / static_cast<double>(pose_n_));
      rep_.heading_rms = std::sqrt(heading_sum2_ / static_cast<double>(pose_n_));
    }
    if (vision_) {
      rep_.vision = vision_->summary();
      rep_.vision_applied = estimate_.fusion().counts().applied;
      rep_.vision_gated = estimate_.fusion().counts().gated;
    }
    rep_.wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    if (truth_) truth_->commit();
    if (log_) log_->commit();
    return rep_;
  }
  std::uint64_t last_line() const { return rep_.last_line; }
  static constexpr double kRamp = 0.5;  // [s] from full speed to standing, and back
  // Why the print must stop ("" while it can go on).
  std::string failure() const { return plant_.failure(); }

 private:
  // The plan at `x` periods from the buffer's front, its rates those of the scaled clock.
  PlanPoint at(double x) const {
    const auto i = std::min(static_cast<std::size_t>(x), buf_.size() - 1);
    const double f = std::min(x - static_cast<double>(i), 1.0);
    const PlanPoint& a = buf_[i];
    const PlanPoint& b = buf_[std::min(i + 1, buf_.size() - 1)];
    PlanPoint r = a;
    if (f > 0) {
      r.t = a.t + f * (b.t - a.t);
      r.nozzle = a.nozzle + f * (b.nozzle - a.nozzle);
      r.e = a.e + f * (b.e - a.e);
      r.q = a.q + f * (b.q - a.q);
      r.eta = a.eta + f * (b.eta - a.eta);
    }
    r.eta *= s_;
    return r;
  }
  // Keys and signals; the pause's ramp.
  void controls() {
    for (int n = take_usr1_requests(); n > 0; --n) pause_ = !pause_;
    if (keys_) {
      for (int c; (c = keys_->poll()) >= 0;) {
        if (c == 'p' || c == 'P' || c == ' ') pause_ = !pause_;
        if (c == 'x' || c == 'X') emergency_stop();
      }
    }
    const double step = T_ / kRamp;
    s_ = pause_ ? std::max(0.0, s_ - step) : std::min(1.0, s_ + step);
  }

  void period(const PlanPoint& a, const PlanPoint& b, const PlanPoint& c) {
    control::JointReference ref;
    ref.q = a.q;
    ref.eta = a.eta;
    ref.eta_previous = eta_previous_;
    ref.nozzle = a.nozzle;
    ref.nozzle_next = b.nozzle;
    ref.nozzle_ahead = c.nozzle;
    eta_previous_ = a.eta;
    if (device_.read(tel_)) {
      estimate_.update(tel_);
      device_clock_ = tel_.time - plant_.time();  // the encoders' clock against the plant's
    }
    if (vision_) {
      poses_.clear();
      vision_->poll(plant_.time(), estimate_.q().head<3>(), poses_);
      for (TimedPose& m : poses_) {
        m.time += device_clock_;  // the exposure in the clock of the odometry
        estimate_.vision(m);
      }
    }
    drivers::MotorCommand cmd = controller_.step(ref, estimate_);
    cmd.extruder = extruder_.to(b.e);
    device_.write(cmd);
    rep_.beta_clamped += static_cast<std::uint64_t>(controller_.clamped());
    plant_.end_period(T_);
    ++tick_;
    // The nozzle at the end of the period against the plan there; while extruding (or, for a
    // plan without extrusion, always): the true one on the simulator (whose extruder follows
    // its command exactly), the measured one (FK of the estimate) on a real robot.
    const sim::Robot* robot = plant_.truth();
    const Eigen::Vector3d nozzle = robot ? robot->nozzle() : model_.nozzle(estimate_.q());
    if (robot) {  // the estimate against the truth
      const kinematics::Q qh = estimate_.q();
      const double e = (qh.head<2>() - robot->q().head<2>()).norm();
      const double h = std::remainder(qh[2] - robot->q()[2], 2 * 3.141592653589793);
      pose_sum2_ += e * e;
      heading_sum2_ += h * h;
      ++pose_n_;
      rep_.pose_max = std::max(rep_.pose_max, e);
    }
    if (every_ || a.e > e_before_ + 1e-12) err_.add((nozzle - b.nozzle).norm());
    e_before_ = a.e;
    if (truth_ && robot) {
      const sim::TrueQ& q = robot->q();
      truth_->row({robot->time(), q[0], q[1], q[2], q[3], q[4], q[5], nozzle.x(), nozzle.y(),
                   nozzle.z(), units::m_to_mm(plant_.extruded().value_or(b.e))});
    }
    if (log_) {
      const kinematics::Q qh = estimate_.q();
      const kinematics::Eta& u = controller_.commanded();
      log_->row({plant_.time(),
                 static_cast<double>(a.line),
                 qh[0],
                 qh[1],
                 qh[2],
                 qh[3],
                 qh[4],
                 qh[5],
                 ref.q[0],
                 ref.q[1],
                 ref.q[2],
                 ref.q[3],
                 ref.q[4],
                 ref.q[5],
                 u[0],
                 u[1],
                 u[2],
                 u[3],
                 u[4],
                 static_cast<double>(cmd.beta[0]),
                 static_cast<double>(cmd.beta[1]),
                 static_cast<double>(cmd.beta[2]),
                 static_cast<double>(cmd.beta[3]),
                 static_cast<double>(cmd.beta[4]),
                 tel_.battery});
    }
    rep_.last_line = a.line;
    rep_.final_error = (nozzle - b.nozzle).norm();
  }

  bool every_;
  double T_;
  Plant& plant_;
  drivers::Device& device_;
  control::StateEstimator estimate_;
  control::Controller controller_;
  kinematics::RobotModel model_;
  drivers::Telemetry tel_;
  std::optional<NumberCsv> truth_, log_;
  ErrorStats err_;
  PrintReport rep_;
  kinematics::Eta eta_previous_ = kinematics::Eta::Zero();
  std::deque<PlanPoint> buf_;  // planned periods from the one under way
  double phase_ = 0;           // [periods] the plan's clock, from buf_'s front
  double s_ = 1;               // the plan's clock rate (1: as planned, 0: paused)
  bool pause_ = false, estop_ = false;
  TerminalKeys* keys_ = nullptr;
  std::uint64_t tick_ = 0;
  double e_before_ = 0;
  ExtruderSteps extruder_;  // the plan's E, from 0
  std::chrono::steady_clock::time_point wall_start_;
  std::unique_ptr<PoseSource> vision_;
  std::vector<TimedPose> poses_;
  double device_clock_ = 0;  // [s] the telemetry's time less the plant's
  double pose_sum2_ = 0, heading_sum2_ = 0;
  std::uint64_t pose_n_ = 0;
};

PrintReport print_gcode(gcode::Reader& reader, const Config& config, const PrintRun& run,
                        Plant& plant, Progress* progress) {
  control::Feedforward plan(config, run.thesis_method);
  planner::Planner planner(config);
  planner.set_start(plan.nozzle());
  planner::Sampler sampler(config.control.rate_hz);
  sampler.set_start(plan.nozzle());
  ClosedLoop loop(config, run, false, plant);
  TerminalKeys keys(run.keys);
  if (keys.active()) loop.set_keys(&keys);
  std::string failure;
  const auto stopping = [&] {
    if (failure.empty()) failure = loop.failure();
    return interrupted() || !failure.empty() || loop.emergency();
  };
  // The feed-forward needs each sample and the next: a period is planned one sample late.
  planner::Sample a, b;
  bool have_a = false;
  const auto planned = [&](const planner::Sample& now, const planner::Sample& next) {
    const control::FeedforwardStep& ff = plan.step(now.position, next.position);
    loop.push({now.t, now.line, now.position, now.e, ff.q, ff.eta});
  };
  const auto run_samples = [&] {
    planner::Segment seg;
    while (planner.pop(seg)) sampler.push(seg);
    while (sampler.next(b)) {
      if (have_a) planned(a, b);
      a = b;
      have_a = true;
      if (stopping()) return;
    }
  };
  int layer = 0;
  std::uint64_t m112 = 0;  // the line of an M112: the job ends there, with an emergency stop
  while (const gcode::Item* item = reader.next()) {
    if (item->type == gcode::Item::Type::move) {
      planner.add(item->move);
    } else {
      if (item->action.kind == ActionKind::layer_change) ++layer;
      if (item->action.kind == ActionKind::emergency_stop) {
        m112 = item->action.line;
        break;
      }
      planner.add(item->action);
    }
    run_samples();
    if (progress && progress->enabled())
      progress->update_with(reader.bytes_read(), fmt::format("line {}, layer {}{}",
                                                             format_count(loop.last_line()), layer,
                                                             loop.paused() ? "  PAUSED (p resumes)"
                                                             : loop.pausing() ? "  pausing..."
                                                                              : ""));
    if (stopping()) break;
  }
  if (!stopping()) {
    planner.finish();
    sampler.finish();
    run_samples();
    if (have_a) planned(a, a);  // standing at the end
  }
  if (m112 > 0 && !interrupted() && failure.empty()) {
    loop.emergency_stop();  // what came before it ran; now every motor stops at once
    failure = fmt::format("M112 at line {}: emergency stop", m112);
  } else if (loop.emergency() && failure.empty()) {
    failure = "emergency stop (the x key)";
  }
  PrintReport r = loop.finish(stopping());
  r.failure = failure;
  return r;
}

PrintReport print_joints(planner::JointTrajectory& traj, planner::JointSample s,
                         const Config& config, const PrintRun& run, Plant& plant) {
  const kinematics::RobotModel model(config.geometry);
  ClosedLoop loop(config, run, true, plant);
  TerminalKeys keys(run.keys);
  if (keys.active()) loop.set_keys(&keys);
  std::string failure;
  do {
    loop.push({s.t, s.line, model.nozzle(s.q), 0.0, s.q, s.eta});
    if (failure.empty()) failure = loop.failure();
    if (interrupted() || !failure.empty() || loop.emergency()) break;
  } while (traj.next(s));
  if (loop.emergency() && failure.empty()) failure = "emergency stop (the x key)";
  PrintReport r = loop.finish(interrupted() || !failure.empty());
  r.failure = failure;
  return r;
}

}  // namespace

PrintReport print_on_sim(gcode::Reader& reader, const Config& config, const PrintRun& run,
                         Progress* progress) {
  if (run.serial_stack) {
    PtySimPlant plant(config, run.fast, run.firmware);
    return print_gcode(reader, config, run, plant, progress);
  }
  SimPlant plant(config, run.fast);
  return print_gcode(reader, config, run, plant, progress);
}

PrintReport print_joints_on_sim(planner::JointTrajectory& traj, const Config& config,
                                const PrintRun& run) {
  const kinematics::RobotModel model(config.geometry);
  planner::JointSample s;
  if (!traj.next(s)) return {};
  // The robot stands where the plan starts.
  Config start = config;
  start.platform.initial_pose = s.q.head<3>();
  start.platform.initial_arm = s.q.tail<3>();
  if (run.serial_stack) {
    PtySimPlant plant(start, run.fast, run.firmware);
    return print_joints(traj, s, start, run, plant);
  }
  SimPlant plant(start, run.fast);
  return print_joints(traj, s, start, run, plant);
}

int run_print(const PrintOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  const auto usage = [](const std::string& m) {
    fmt::print(stderr, "mmprint print: error: {}\n", m);
    return kExitUsage;
  };
  if (o.sim == !o.port.empty())
    return usage(o.sim ? "--sim and --port: the built-in simulator or a bridge, not both"
                       : "where to print: --port DEV (a bridge, or the link `mmprint sim "
                         "--pty-link` made), or --sim (the built-in simulator)");
  if (!o.sim && (o.fast || !o.truth_log.empty() || !o.firmware.empty()))
    return usage(
        fmt::format("{} goes with --sim (a real robot runs in real time, and its truth "
                    "is the simulator's: mmprint sim --truth-log)",
                    o.fast                 ? "--fast"
                    : !o.truth_log.empty() ? "--truth-log"
                                           : "--firmware"));
  // The cameras: on the simulator, its own (rendered from the true pose); a real robot's,
  // its configured sources through cv::VideoCapture — both in mmprint-vision.
  const bool cameras = config.vision.enabled && !o.no_vision;
  // A real robot's cameras are its configured sources; none named: odometry alone (`mmprint
  // sim`'s streams are named in examples/robots/sim-cameras.yaml).
  const bool real_cameras =
      cameras && !o.sim &&
      (!config.vision.left.source.empty() || !config.vision.right.source.empty());
  if ((cameras && o.sim && !simulated_cameras()) || (real_cameras && !captured_cameras()))
    return run_with_cameras();
  DiagnosticLog log;
  gcode::Options options;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };
  PrintRun run;
  if (cameras && o.sim)
    run.vision = [&config, fast = o.fast](const sim::Robot* truth) -> std::unique_ptr<PoseSource> {
      if (!truth) return nullptr;
      // In real time through the cameras' streams, as a real robot's are read; --fast has no
      // real time to stream in: the frames go to the pipeline in process.
      if (!fast) return std::make_unique<StreamedCameras>(config, *truth);
      return simulated_cameras()(config, *truth, fast);
    };

  run.fast = o.fast;
  run.truth_log = o.truth_log;
  run.log = o.log;
  run.thesis_method = o.method == "thesis";
  // Real time: the simulator behind a pseudo-terminal, the host on its serial stack — the
  // demo runs what a real bridge would. --fast: the simulator in process behind the same
  // Device seam, 6× faster than through the pty's two hops a period (measured: 465× against
  // 74× real time).
  // The firmware's image can only be reached through the line.
  run.serial_stack = !o.fast || !o.firmware.empty();
  run.firmware = o.firmware;
  run.keys = !o.quiet && o.file != "-";
  std::string name = o.file;
  PrintReport r;
  const bool joints = is_joint_plan_file(o.file);
  try {
    // The file first (a bad one fails before the robot is touched), then the robot.
    std::optional<planner::JointTrajectory> traj;
    std::optional<gcode::Reader> reader;
    if (joints) {  // a joint-space plan (the thesis' experiment): no G-code, no extrusion
      traj.emplace(load_joint_plan(o.file, config));
    } else {
      reader.emplace(gcode::open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config,
                     options);
      name = reader->name();
    }
    // The cameras before the robot: a camera that cannot be opened stops the print here.
    if (real_cameras) {
      auto opened = std::make_shared<std::unique_ptr<PoseSource>>(captured_cameras()(config));
      run.vision = [opened](const sim::Robot*) { return std::move(*opened); };
    }
    std::unique_ptr<Plant> port;
    try {
      if (!o.sim) port = std::make_unique<PortPlant>(o.port, o.quiet);
    } catch (const DeviceError& e) {
      fmt::print(stderr, "{}\n", e.what());
      return kExitDevice;
    }
    if (joints) {
      if (port) {
        planner::JointSample s;
        if (traj->next(s)) r = print_joints(*traj, s, config, run, *port);
      } else {
        r = print_joints_on_sim(*traj, config, run);
      }
    } else {
      Progress progress(
          o.sim ? (o.fast ? "print (simulated, fast)" : "print (simulated)") : "print",
          reader->size(), !o.quiet && stderr_is_terminal());
      r = port ? print_gcode(*reader, config, run, *port, &progress)
               : print_on_sim(*reader, config, run, &progress);
      progress.clear();
    }
  } catch (const DeviceError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitDevice;
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  for (const std::string& w : log.warning_lines()) fmt::print(stderr, "{}\n", w);
  fmt::print("{} on {}{}\n", name, o.sim ? "the simulated robot" : "the bridge at " + o.port,
             run.thesis_method ? " (the thesis' method)" : "");
  if (o.sim)
    fmt::print("  {:<15} {} simulated in {:.1f} s ({:.0f}× real time)\n", "duration",
               format_duration(r.duration), r.wall, r.duration / std::max(r.wall, 1e-9));
  else
    fmt::print("  {:<15} {}\n", "duration", format_duration(r.duration));
  fmt::print(
      "  {:<15} rms {:.3f} mm, p95 {:.3f} mm, max {:.3f} mm over {} periods ({} "
      "nozzle against the plan)\n",
      joints ? "nozzle" : "while extruding", units::m_to_mm(r.rms), units::m_to_mm(r.p95),
      units::m_to_mm(r.max), format_count(r.extruding_samples), o.sim ? "true" : "measured");
  if (r.beta_clamped > 0)
    fmt::print("  {:<15} {} bytes clamped to 0..255\n", "beta", format_count(r.beta_clamped));
  if (!r.link.empty() && (!o.sim || !o.firmware.empty()))
    fmt::print("  {:<15} {}\n", "link", r.link);
  if (!r.vision.empty()) {
    fmt::print("  {:<15} {}\n", "cameras", r.vision);
    // The estimate against the truth only where there is one (--sim): a robot on a port,
    // real or `mmprint sim`'s, has none to show.
    fmt::print("  {:<15} {} poses fused, {} refused by the gate{}\n", "fusion",
               format_count(r.vision_applied), format_count(r.vision_gated),
               o.sim ? fmt::format("; the estimate within {:.3f} mm RMS of the true platform "
                                   "({:.3f} mm at worst), heading {:.2f} mrad RMS",
                                   units::m_to_mm(r.pose_rms), units::m_to_mm(r.pose_max),
                                   r.heading_rms * 1e3)
                     : std::string());
  } else if (o.sim && r.pose_rms > 0) {
    fmt::print(
        "  {:<15} odometry alone: the estimate within {:.3f} mm RMS of the true platform "
        "({:.3f} mm at worst)\n",
        "platform", units::m_to_mm(r.pose_rms), units::m_to_mm(r.pose_max));
  }
  if (!r.failure.empty()) {
    fmt::print(stderr, "{}: {}: stopped after line {}; all motors stopped (β = 128)\n", name,
               r.failure, r.last_line);
    return kExitDevice;
  }
  if (r.interrupted) {
    fmt::print(stderr, "{}: interrupted: stopped after line {}; all motors stopped (β = 128)\n",
               name, r.last_line);
    return kExitInterrupted;
  }
  fmt::print("  {:<15} line {}, {:.3f} mm from the planned end\n", "ended", r.last_line,
             units::m_to_mm(r.final_error));
  return kExitOk;
}

}  // namespace mmprint::host
