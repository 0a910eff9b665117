// mmprint print FILE --sim: the closed loop on the simulated robot. Per control period: the
// planned nozzle sample → the feed-forward (guide, IK: q_d, η_d) → the state estimate from the
// encoders → the controllers → five speed bytes → the device; the device's time advances by
// one period, paced to the wall clock unless --fast.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "mmprint/control/closed_loop.hpp"
#include "mmprint/control/feedforward.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/gcode/reader.hpp"
#include "mmprint/host/atomic_file.hpp"
#include "mmprint/host/commands.hpp"
#include "mmprint/host/diagnostics.hpp"
#include "mmprint/host/joint_plan.hpp"
#include "mmprint/host/print.hpp"
#include "mmprint/host/progress.hpp"
#include "mmprint/host/text.hpp"
#include "mmprint/host/trajectory_csv.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "mmprint/sim/sim_device.hpp"
#include "number_csv.hpp"

namespace mmprint::host {

namespace {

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

// The closed loop on the simulated robot, fed one planned period at a time. It runs a period
// when it holds three (now, one on, two on: the controller leads by one).
class SimLoop {
 public:
  SimLoop(const Config& config, const PrintRun& run, bool every_period)
      : run_(run),
        every_(every_period),
        T_(1.0 / config.control.rate_hz),
        device_(config),
        estimate_(config),
        controller_(config, run.thesis_method) {
    device_.configure(drivers::BoardSettings{});
    device_.read(tel_);
    estimate_.reset(control::Feedforward::initial_q(config), tel_);
    if (!run.truth_log.empty()) truth_.emplace(run.truth_log, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e");
    if (!run.log.empty())
      log_.emplace(run.log,
                   "t,line,x_q,y_q,theta_q,rot_q,z_q,r_q,x_qd,y_qd,theta_qd,rot_qd,z_qd,r_qd,v,"
                   "omega,rot_dot,z_dot,r_dot,beta_left,beta_right,beta_rot,beta_z,beta_r,battery");
    wall_start_ = std::chrono::steady_clock::now();
  }

  void push(const PlanPoint& p) {
    if (have_ < 3) {
      w_[static_cast<std::size_t>(have_++)] = p;
      if (have_ < 3) return;
    } else {
      w_[0] = w_[1];
      w_[1] = w_[2];
      w_[2] = p;
    }
    period(w_[0], w_[1], w_[2]);
  }

  // The last period (standing at the end), the stop, the logs; the report.
  PrintReport finish(bool interrupted) {
    if (!interrupted && have_ == 3) push(w_[2]);
    rep_.interrupted = interrupted;
    // Stopping: the boards ramp every motor down (their acceleration register), then stop.
    device_.stop();
    device_.advance(0.5);
    rep_.duration = device_.time();
    rep_.rms = err_.rms();
    rep_.p95 = err_.p95();
    rep_.max = err_.max();
    rep_.extruding_samples = err_.count();
    rep_.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    if (truth_) truth_->commit();
    if (log_) log_->commit();
    return rep_;
  }
  std::uint64_t last_line() const { return rep_.last_line; }

 private:
  void period(const PlanPoint& a, const PlanPoint& b, const PlanPoint& c) {
    control::JointReference ref;
    ref.q = a.q;
    ref.eta = a.eta;
    ref.eta_previous = eta_previous_;
    ref.nozzle = a.nozzle;
    ref.nozzle_next = b.nozzle;
    ref.nozzle_ahead = c.nozzle;
    eta_previous_ = a.eta;
    if (device_.read(tel_)) estimate_.update(tel_);
    const drivers::MotorCommand cmd = controller_.step(ref, estimate_);
    device_.write(cmd);
    rep_.beta_clamped += static_cast<std::uint64_t>(controller_.clamped());
    if (!run_.fast)  // paced: this period ends T after the last one, on the wall clock
      std::this_thread::sleep_until(wall_start_ + std::chrono::duration<double>(static_cast<double>(tick_ + 1) * T_));
    device_.advance(T_);
    ++tick_;
    const sim::Robot& robot = device_.robot();
    const Eigen::Vector3d nozzle = robot.nozzle();
    const sim::TrueQ& q = robot.q();
    // The nozzle at the end of the period against the plan there; while extruding (or, for a
    // plan without extrusion, always). The simulated extruder follows its command exactly.
    if (every_ || a.e > e_before_ + 1e-12) err_.add((nozzle - b.nozzle).norm());
    e_before_ = a.e;
    if (truth_)
      truth_->row({robot.time(), q[0], q[1], q[2], q[3], q[4], q[5], nozzle.x(), nozzle.y(),
                   nozzle.z(), units::m_to_mm(b.e)});
    if (log_) {
      const kinematics::Q qh = estimate_.q();
      const kinematics::Eta& u = controller_.commanded();
      log_->row({robot.time(), static_cast<double>(a.line), qh[0], qh[1], qh[2], qh[3], qh[4],
                 qh[5], ref.q[0], ref.q[1], ref.q[2], ref.q[3], ref.q[4], ref.q[5], u[0], u[1],
                 u[2], u[3], u[4], static_cast<double>(cmd.beta[0]),
                 static_cast<double>(cmd.beta[1]), static_cast<double>(cmd.beta[2]),
                 static_cast<double>(cmd.beta[3]), static_cast<double>(cmd.beta[4]), tel_.battery});
    }
    rep_.last_line = a.line;
    rep_.final_error = (nozzle - b.nozzle).norm();
  }

  const PrintRun& run_;
  bool every_;
  double T_;
  sim::SimDevice device_;
  control::StateEstimator estimate_;
  control::Controller controller_;
  drivers::Telemetry tel_;
  std::optional<NumberCsv> truth_, log_;
  ErrorStats err_;
  PrintReport rep_;
  kinematics::Eta eta_previous_ = kinematics::Eta::Zero();
  std::array<PlanPoint, 3> w_;
  int have_ = 0;
  std::uint64_t tick_ = 0;
  double e_before_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
};

}  // namespace

PrintReport print_on_sim(gcode::Reader& reader, const Config& config, const PrintRun& run,
                         Progress* progress) {
  control::Feedforward plan(config, run.thesis_method);
  planner::Planner planner(config);
  planner.set_start(plan.nozzle());
  planner::Sampler sampler(config.control.rate_hz);
  sampler.set_start(plan.nozzle());
  SimLoop loop(config, run, false);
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
      if (interrupted()) return;
    }
  };
  int layer = 0;
  while (const gcode::Item* item = reader.next()) {
    if (item->type == gcode::Item::Type::move) {
      planner.add(item->move);
    } else {
      if (item->action.kind == ActionKind::layer_change) ++layer;
      planner.add(item->action);
    }
    run_samples();
    if (progress && progress->enabled())
      progress->update_with(reader.bytes_read(),
                            fmt::format("line {}, layer {}", format_count(loop.last_line()), layer));
    if (interrupted()) break;
  }
  if (!interrupted()) {
    planner.finish();
    sampler.finish();
    run_samples();
    if (have_a) planned(a, a);  // standing at the end
  }
  return loop.finish(interrupted());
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
  SimLoop loop(start, run, true);
  do {
    loop.push({s.t, s.line, model.nozzle(s.q), 0.0, s.q, s.eta});
    if (interrupted()) break;
  } while (traj.next(s));
  return loop.finish(interrupted());
}

int run_print(const PrintOptions& o) {
  std::optional<Config> loaded = command_config(o.config);
  if (!loaded) return kExitUsage;
  const Config& config = *loaded;
  if (!o.sim) {
    fmt::print(stderr,
               "mmprint print: error: {}: a real bridge needs the serial link, which is not "
               "there yet; use --sim to print on the built-in simulator\n",
               o.port.empty() ? "no --port" : "--port " + o.port);
    return kExitUsage;
  }
  DiagnosticLog log;
  gcode::Options options;
  options.on_diagnostic = [&log](const gcode::Diagnostic& d) { log.add(d); };
  PrintRun run;
  run.fast = o.fast;
  run.truth_log = o.truth_log;
  run.log = o.log;
  run.thesis_method = o.method == "thesis";
  try {
    PrintReport r;
    std::string name = o.file;
    const bool joints = is_joint_plan_file(o.file);
    if (joints) {  // a joint-space plan (the thesis' experiment): no G-code, no extrusion
      planner::JointTrajectory traj = load_joint_plan(o.file, config);
      r = print_joints_on_sim(traj, config, run);
    } else {
      gcode::Reader reader(gcode::open_source(o.file), o.file == "-" ? "<stdin>" : o.file,
                           config, options);
      name = reader.name();
      Progress progress(o.fast ? "print (simulated, fast)" : "print (simulated)", reader.size(),
                        !o.quiet && stderr_is_terminal());
      r = print_on_sim(reader, config, run, &progress);
      progress.clear();
    }
    for (const std::string& w : log.warning_lines()) fmt::print(stderr, "{}\n", w);
    fmt::print("{} on the simulated robot{}\n", name,
               run.thesis_method ? " (the thesis' method)" : "");
    fmt::print("  {:<15} {} simulated in {:.1f} s ({:.0f}× real time)\n", "duration",
               format_duration(r.duration), r.wall, r.duration / std::max(r.wall, 1e-9));
    fmt::print("  {:<15} rms {:.3f} mm, p95 {:.3f} mm, max {:.3f} mm over {} periods (true "
               "nozzle against the plan)\n",
               joints ? "nozzle" : "while extruding", units::m_to_mm(r.rms),
               units::m_to_mm(r.p95), units::m_to_mm(r.max), format_count(r.extruding_samples));
    if (r.beta_clamped > 0)
      fmt::print("  {:<15} {} bytes clamped to 0..255\n", "beta", format_count(r.beta_clamped));
    if (r.interrupted) {
      fmt::print(stderr, "{}: interrupted: stopped after line {}; all motors stopped (β = 128)\n",
                 name, r.last_line);
      return kExitInterrupted;
    }
    fmt::print("  {:<15} line {}, {:.3f} mm from the planned end\n", "ended", r.last_line,
               units::m_to_mm(r.final_error));
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace mmprint::host
