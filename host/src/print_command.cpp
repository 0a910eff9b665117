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
#include "mmprint/host/print.hpp"
#include "mmprint/host/progress.hpp"
#include "mmprint/host/text.hpp"
#include "mmprint/host/trajectory_csv.hpp"
#include "mmprint/planner/trajectory.hpp"
#include "mmprint/sim/sim_device.hpp"

namespace mmprint::host {

namespace {

// A CSV of numbers, buffered, into an AtomicFile (nothing appears unless it completes).
class NumberCsv {
 public:
  NumberCsv(const std::string& path, const char* header) : file_(path) {
    buffer_ = header;
    buffer_ += '\n';
  }
  void row(std::initializer_list<double> values, int decimals = 7) {
    char cell[40];
    bool first = true;
    for (const double v : values) {
      if (!first) buffer_ += ',';
      first = false;
      buffer_.append(cell, write_fixed(cell, v, decimals));
    }
    buffer_ += '\n';
    if (buffer_.size() > (1u << 20)) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  void flush() {
    file_.write(buffer_);
    buffer_.clear();
  }
  AtomicFile file_;
  std::string buffer_;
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

}  // namespace

PrintReport print_on_sim(gcode::Reader& reader, const Config& config, const PrintRun& run,
                         Progress* progress) {
  PrintReport rep;
  const double T = 1.0 / config.control.rate_hz;
  control::Feedforward plan(config, run.thesis_method);
  planner::Planner planner(config);
  planner.set_start(plan.nozzle());
  planner::Sampler sampler(config.control.rate_hz);
  sampler.set_start(plan.nozzle());
  sim::SimDevice device(config);
  device.configure(drivers::BoardSettings{});
  control::StateEstimator estimate(config);
  control::Controller controller(config, run.thesis_method);
  drivers::Telemetry tel;
  device.read(tel);
  estimate.reset(control::Feedforward::initial_q(config), tel);

  std::optional<NumberCsv> truth, log;
  if (!run.truth_log.empty())
    truth.emplace(run.truth_log, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e");
  if (!run.log.empty())
    log.emplace(run.log,
                "t,line,x_q,y_q,theta_q,rot_q,z_q,r_q,x_qd,y_qd,theta_qd,rot_qd,z_qd,r_qd,v,omega,"
                "rot_dot,z_dot,r_dot,beta_left,beta_right,beta_rot,beta_z,beta_r,battery");
  ErrorStats err;
  kinematics::Eta eta_previous = kinematics::Eta::Zero();
  const auto wall_start = std::chrono::steady_clock::now();
  std::uint64_t tick = 0;
  double e_before = 0;

  const auto period = [&](const planner::Sample& a, const planner::Sample& b,
                          const planner::Sample& c) {
    const control::FeedforwardStep& ff = plan.step(a.position, b.position);
    control::JointReference ref;
    ref.q = ff.q;
    ref.eta = ff.eta;
    ref.eta_previous = eta_previous;
    ref.nozzle = a.position;
    ref.nozzle_next = b.position;
    ref.nozzle_ahead = c.position;
    eta_previous = ff.eta;
    if (device.read(tel)) estimate.update(tel);
    const drivers::MotorCommand cmd = controller.step(ref, estimate);
    device.write(cmd);
    rep.beta_clamped += static_cast<std::uint64_t>(controller.clamped());
    if (!run.fast) {  // paced: this period ends T after the last one, on the wall clock
      std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(static_cast<double>(tick + 1) * T));
    }
    device.advance(T);
    ++tick;
    const sim::Robot& robot = device.robot();
    const Eigen::Vector3d nozzle = robot.nozzle();
    const sim::TrueQ& q = robot.q();
    const double e_mm = units::m_to_mm(b.e);  // the extruder, at the end of the period
    if (a.e > e_before + 1e-12) err.add((nozzle - b.position).norm());  // while extruding
    e_before = a.e;
    if (truth)
      truth->row({robot.time(), q[0], q[1], q[2], q[3], q[4], q[5], nozzle.x(), nozzle.y(),
                  nozzle.z(), e_mm});
    if (log) {
      const kinematics::Q qh = estimate.q();
      const kinematics::Eta& u = controller.commanded();
      log->row({robot.time(), static_cast<double>(a.line), qh[0], qh[1], qh[2], qh[3], qh[4],
                qh[5], ref.q[0], ref.q[1], ref.q[2], ref.q[3], ref.q[4], ref.q[5], u[0], u[1],
                u[2], u[3], u[4], static_cast<double>(cmd.beta[0]),
                static_cast<double>(cmd.beta[1]), static_cast<double>(cmd.beta[2]),
                static_cast<double>(cmd.beta[3]), static_cast<double>(cmd.beta[4]), tel.battery});
    }
    rep.last_line = a.line;
    rep.final_error = (nozzle - b.position).norm();
  };

  // Three samples at a time: now, one period on, and two (the controller leads by one).
  std::array<planner::Sample, 3> w;
  int have = 0;
  const auto push_sample = [&](const planner::Sample& s) {
    if (have < 3) {
      w[static_cast<std::size_t>(have++)] = s;
      if (have < 3) return;
    } else {
      w[0] = w[1];
      w[1] = w[2];
      w[2] = s;
    }
    period(w[0], w[1], w[2]);
  };
  planner::Sample next;
  const auto run_samples = [&] {
    planner::Segment seg;
    while (planner.pop(seg)) sampler.push(seg);
    while (sampler.next(next)) {
      push_sample(next);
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
    if (progress)
      progress->update_with(reader.bytes_read(),
                            fmt::format("line {}, layer {}", format_count(rep.last_line), layer));
    if (interrupted()) break;
  }
  if (!interrupted()) {
    planner.finish();
    sampler.finish();
    run_samples();
    if (have == 3) push_sample(w[2]);  // the last period, standing at the end
  }
  rep.interrupted = interrupted();
  // Stopping: the boards ramp every motor down (their acceleration register), then stop.
  device.stop();
  device.advance(0.5);
  rep.duration = device.time();
  rep.rms = err.rms();
  rep.p95 = err.p95();
  rep.max = err.max();
  rep.extruding_samples = err.count();
  rep.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (truth) truth->commit();
  if (log) log->commit();
  return rep;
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
  try {
    gcode::Reader reader(gcode::open_source(o.file), o.file == "-" ? "<stdin>" : o.file, config,
                         options);
    Progress progress(o.fast ? "print (simulated, fast)" : "print (simulated)", reader.size(),
                      !o.quiet && stderr_is_terminal());
    PrintRun run;
    run.fast = o.fast;
    run.truth_log = o.truth_log;
    run.log = o.log;
    run.thesis_method = o.method == "thesis";
    const PrintReport r = print_on_sim(reader, config, run, &progress);
    progress.clear();
    for (const std::string& w : log.warning_lines()) fmt::print(stderr, "{}\n", w);
    fmt::print("{} on the simulated robot{}\n", reader.name(),
               run.thesis_method ? " (the thesis' method)" : "");
    fmt::print("  {:<15} {} simulated in {:.1f} s ({:.0f}× real time)\n", "duration",
               format_duration(r.duration), r.wall, r.duration / std::max(r.wall, 1e-9));
    fmt::print("  {:<15} rms {:.3f} mm, p95 {:.3f} mm, max {:.3f} mm over {} periods (true "
               "nozzle against the plan)\n",
               "while extruding", units::m_to_mm(r.rms), units::m_to_mm(r.p95),
               units::m_to_mm(r.max), format_count(r.extruding_samples));
    if (r.beta_clamped > 0)
      fmt::print("  {:<15} {} bytes clamped to 0..255\n", "beta", format_count(r.beta_clamped));
    if (r.interrupted) {
      fmt::print(stderr, "{}: interrupted: stopped after line {}; all motors stopped (β = 128)\n",
                 reader.name(), r.last_line);
      return kExitInterrupted;
    }
    fmt::print("  {:<15} line {}, {:.3f} mm from the planned end\n", "ended",
               r.last_line, units::m_to_mm(r.final_error));
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace mmprint::host
