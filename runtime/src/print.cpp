#include "mmprint/runtime/print.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numbers>
#include <optional>
#include <vector>

#include "mmprint/control/closed_loop.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/stop.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/drivers/md25_interface.hpp"
#include "mmprint/runtime/error_stats.hpp"
#include "mmprint/runtime/extruder_steps.hpp"
#include "mmprint/runtime/number_csv.hpp"
#include "mmprint/runtime/start_move.hpp"

namespace mmprint::runtime {

namespace {

// The boards as a method drives them: the thesis' computes eq. 37's voltage, which only a
// board that does not regulate speed applies as such.
Config board_config(const Config& config, bool thesis_method) {
  Config c = config;
  if (thesis_method) c.md25.regulation = 0;
  return c;
}

// The closed loop, fed one planned period at a time. It runs a period when it holds three
// (now, one on, two on: the controller leads by one).
class ClosedLoop {
 public:
  ClosedLoop(const Config& config, const PrintOptions& o, Machine& machine, const Operator& op)
      : every_(o.every_period),
        T_(1.0 / config.control.rate_hz),
        machine_(machine),
        op_(op),
        estimate_(config),
        controller_(config, o.thesis_method),
        md25_(board_config(config, o.thesis_method)),
        model_(config.geometry),
        extruder_(config.print_head.extruder_steps, 0.0),
        pc_(config.print),
        z_max_(config.limits.z_q[1]),
        stall_current_(config.motor.stall_current),
        lift_rate_(0.5 * config.limits.velocity.z_dot) {
    machine_.connect(md25_.settings(), &tel_);
    md25_.reset(tel_);
    estimate_.reset(control::Feedforward::initial_q(config), md25_.reading(tel_));
    if (o.cameras) vision_ = o.cameras(machine_);
    rep_.truth = machine_.truth().has_value();
    if (!o.truth_log.empty() && rep_.truth)
      truth_.emplace(o.truth_log, "t,x_q,y_q,theta_q,rot_q,z_q,r_q,x,y,z,e", o.inputs);
    if (!o.log.empty())
      log_.emplace(o.log,
                   "t,line,x_q,y_q,theta_q,rot_q,z_q,r_q,x_qd,y_qd,theta_qd,rot_qd,z_qd,r_qd,v,"
                   "omega,rot_dot,z_dot,r_dot,beta_left,beta_right,beta_rot,beta_z,beta_r,battery",
                   o.inputs);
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
      if (stopping()) return;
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
  const std::string& fault() const { return fault_; }
  // Every motor stops at once: the operator's key, the file's M112.
  void emergency_stop(std::string why) {
    estop_ = true;
    if (failure_.empty()) failure_ = std::move(why);
    machine_.emergency_stop();
  }
  // The file is bad at this point: the robot stops where it is.
  void refuse(std::string why) {
    failure_ = std::move(why);
    rep_.bad_input = true;
  }
  // Why the print must stop now ("" while it can go on).
  bool stopping() {
    if (failure_.empty()) failure_ = machine_.failure();
    return op_.interrupted() || !failure_.empty() || estop_;
  }

  // The last period (standing at the end), the stop, the logs; the report.
  PrintReport finish() {
    const bool early = stopping();
    if (!early && !buf_.empty()) push(buf_.back());  // the last point once more: reached
    rep_.interrupted = stopping();
    rep_.failure = failure_;
    if (rep_.interrupted && !buf_.empty()) {
      const PlanPoint here = at(phase_);  // where the plan's clock stood
      if (here.line > 0 && !here.staging)
        rep_.stopped = ResumePoint{here.line, true, here.nozzle, here.e, 0};
    }
    // Stopping: the boards ramp every motor down (their acceleration register), then stop.
    machine_.stop(rep_.interrupted);
    machine_.settle();
    rep_.duration = machine_.time();
    rep_.machine = machine_.summary();
    rep_.rms = err_.rms();
    rep_.p95 = err_.p95();
    rep_.p95_exact = err_.exact();
    rep_.max = err_.max();
    rep_.samples = err_.count();
    if (pose_n_ > 0) {
      rep_.pose_rms = std::sqrt(pose_sum2_ / static_cast<double>(pose_n_));
      rep_.heading_rms = std::sqrt(heading_sum2_ / static_cast<double>(pose_n_));
    }
    if (vision_) {
      rep_.vision = vision_->summary();
      rep_.vision_applied = estimate_.fusion().counts().applied;
      rep_.vision_gated = estimate_.fusion().counts().gated;
      rep_.vision_relocalised = estimate_.fusion().counts().relocalised;
      rep_.vision_inconsistent = estimate_.fusion().counts().inconsistent;
      rep_.vision_longest_refused = estimate_.fusion().counts().longest_refused;
      if (rep_.duration - last_fused_ > PrintReport::kVisionGap)
        rep_.vision_gaps.emplace_back(last_fused_, rep_.duration);
    }
    rep_.wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    if (truth_) truth_->commit();
    if (log_) log_->commit();
    return rep_;
  }
  std::uint64_t last_line() const { return rep_.last_line; }
  static constexpr double kRamp = 0.5;  // [s] from full speed to standing, and back
  // [s] a fault's stop along the path: 160 mm/s² from 16 mm/s, within the limits
  static constexpr double kFaultRamp = 0.1;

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
      r.command.eta = a.command.eta + f * (b.command.eta - a.command.eta);
    }
    r.command.eta *= s_;
    return r;
  }
  // The operator's requests; the pause's ramp. A resume clears a fault (the operator has
  // seen it) and waits for the nozzle to be down and primed before the plan's clock moves.
  void controls() {
    for (int n = op_.pause_toggles(); n > 0; --n) {
      pause_ = !pause_;
      if (!pause_) {
        fault_.clear();
        over_since_ = -1;
      }
    }
    if (op_.emergency_stop()) emergency_stop("emergency stop (the x key)");
    const double step = T_ / (fault_.empty() ? kRamp : kFaultRamp);
    s_ = pause_ || lift_ > 0 ? std::max(0.0, s_ - step) : std::min(1.0, s_ + step);
  }

  // A fault: the print pauses at once — along its path in kFaultRamp, then lifted and
  // retracted — and waits for the operator; with nobody there, it stops (exit 4).
  void fault(std::string why) {
    if (!fault_.empty()) return;
    fault_ = std::move(why);
    fault_told_ = false;
    rep_.fault_time = machine_.time();
    pause_ = true;
  }
  void after_lift() {
    if (fault_.empty() || !lifted_) return;
    if (!op_.attended()) {
      failure_ = fault_;
      rep_.fault = true;
    } else if (!fault_told_) {
      op_.note(fmt::format("{}: paused, the nozzle lifted {:.1f} mm; p resumes, Ctrl-C stops",
                           fault_, units::m_to_mm(lift_)));
      fault_told_ = true;
    }
  }

  // A motor asked to turn whose encoder counts nothing (drivers: Md25Interface::silence), the
  // following error (the estimated nozzle against the plan while extruding) and the
  // estimate's trust (camera poses refused, none taken, for print.max_untrusted).
  //
  // A silent motor is a fault when its bytes asked for kSilentCounts counts and none came, or
  // kStallCounts while it draws kStallShare of its stall current, for kSilentTime at least.
  // Measured on the simulated robot's healthy motors (the README's cube, rail600, tube_prusa
  // and the MK3S-profile cube, each motor): silent at most for 10.4 counts asked as they start
  // from rest or turn about through their boards' sluggish regulation; 5.4 while drawing 0.5 A;
  // never while drawing 1 A. 20 counts is twice the first: a jammed leadscrew at its printing
  // speed (about 50 steps, 460 counts/s) is caught after kSilentTime, a motor at one step (9.2
  // counts/s) after 2.2 s — 0.55 s if it is stalled and draws the current. kSilentTime: a motor
  // starting from rest takes its mechanical time (40 ms), the board's regulator the time to
  // make up its friction (0.1 s), the counts a period or two to come back.
  static constexpr double kSilentCounts = 20;
  static constexpr double kStallCounts = 5;
  static constexpr double kStallShare = 0.4;
  static constexpr double kSilentTime = 0.15;  // [s]
  // A following error this soon after a re-localisation is laid to the platform's being moved.
  static constexpr double kMovedWithin = 3.0;  // [s]
  void silent_motors(const PlanPoint& a) {
    static constexpr const char* kMotor[5] = {
        "the left wheel's motor", "the right wheel's motor", "the revolute joint's motor",
        "the vertical leadscrew's motor", "the horizontal leadscrew's motor"};
    for (int m = 0; m < 5; ++m) {
      const drivers::Md25Interface::Silence s = md25_.silence(m);
      const bool stalled = s.current >= kStallShare * stall_current_;
      if (s.seconds < kSilentTime || std::abs(s.asked) < (stalled ? kStallCounts : kSilentCounts))
        continue;
      const std::string cause =
          stalled ? fmt::format(
                        "stalled: it draws {:.1f} A (its stall current {:.1f} A), its "
                        "shaft held",
                        s.current, stall_current_)
                  : fmt::format("its encoder dead or its drive broken: it draws only {:.1f} A",
                                s.current);
      fault(
          fmt::format("{} at line {}: its encoder has counted nothing for {:.2f} s while its "
                      "speed bytes asked for {:.0f} counts — {}",
                      kMotor[m], a.line, s.seconds, std::abs(s.asked), cause));
      return;
    }
  }
  void watch(const PlanPoint& a, const PlanPoint& b, bool extruding) {
    const double now = machine_.time();
    silent_motors(a);
    if (!fault_.empty()) return;
    if (vision_) {
      const control::PoseFusion::Counts& k = estimate_.fusion().counts();
      if (k.applied + k.relocalised != taken_)
        taken_ = k.applied + k.relocalised, last_taken_ = now;
      if (k.gated != refused_) refused_ = k.gated, last_refused_ = now;
      if (last_refused_ - last_taken_ > pc_.max_untrusted)
        fault(
            fmt::format("the estimate is lost at line {}: every camera pose refused for "
                        "{:.1f} s (print.max_untrusted {:.1f} s), disagreeing with the "
                        "odometry and with each other",
                        a.line, last_refused_ - last_taken_, pc_.max_untrusted));
    }
    const kinematics::Q q = estimate_.q();
    const double error = (model_.nozzle(q) - b.nozzle).norm();
    if (!extruding || error <= pc_.max_following_error) {
      over_since_ = -1;
      return;
    }
    if (over_since_ < 0) over_since_ = now;
    if (now - over_since_ < pc_.following_error_time) return;
    // Its cause: each joint's share of the nozzle's error, the platform's heading over the
    // arm's reach, the revolute joint's over r_q.
    const double reach = std::hypot(b.nozzle.x() - q[0], b.nozzle.y() - q[1]);
    const double share[5] = {std::hypot(q[0] - a.q[0], q[1] - a.q[1]),
                             reach * std::abs(units::wrap_angle(q[2] - a.q[2])),
                             q[5] * std::abs(q[3] - a.q[3]), std::abs(q[4] - a.q[4]),
                             std::abs(q[5] - a.q[5])};
    static constexpr const char* kName[5] = {"the platform's position", "the platform's heading",
                                             "the revolute joint", "the vertical leadscrew",
                                             "the horizontal leadscrew"};
    const int worst = static_cast<int>(std::max_element(share, share + 5) - share);
    // A re-localisation just before: the platform was moved where the odometry did not see it.
    std::string moved;
    if (vision_) {
      const control::PoseFusion::Counts& k = estimate_.fusion().counts();
      if (k.relocalised > 0 && now + device_clock_ - k.relocalised_at < kMovedWithin)
        moved = fmt::format(
            "; {:.1f} s before, the cameras re-localised the platform {:.1f} mm and {:.1f} mrad "
            "from where its odometry had it: it was moved (a bump, a wheel's slip)",
            now + device_clock_ - k.relocalised_at,
            units::m_to_mm(k.relocalised_by.head<2>().norm()), 1e3 * k.relocalised_by.z());
    }
    fault(fmt::format(
        "following error at line {}: the nozzle {:.2f} mm from the plan for {:.2f} s "
        "(print.max_following_error {:.2f} mm); the most of it {} ({:.2f} mm at "
        "the nozzle, as estimated){}",
        a.line, units::m_to_mm(error), now - over_since_, units::m_to_mm(pc_.max_following_error),
        kName[worst], units::m_to_mm(share[worst]), moved));
  }

  void period(const PlanPoint& a, const PlanPoint& b, const PlanPoint& c) {
    // Paused: the filament pulled back as the nozzle stops, then the nozzle lifted (within
    // z_q's stroke) at half the leadscrew's speed; resuming, it comes down and is primed
    // before the plan's clock moves again (controls()).
    const bool up = pause_ && s_ == 0;
    if (up && lift_ == 0) retract_ = pc_.pause_retract;
    const double target = up ? std::clamp(z_max_ - a.q[4] - 1e-3, 0.0, pc_.pause_lift) : 0.0;
    const double d = lift_rate_ * T_;
    const auto toward = [&](double l) {
      return l < target ? std::min(l + d, target) : std::max(l - d, target);
    };
    const double l0 = lift_, l1 = toward(l0), l2 = toward(l1);
    lift_ = l1;
    lifted_ = up && lift_ == target;
    if (!up && lift_ == 0) retract_ = 0;
    control::JointReference ref;
    ref.q = a.q;
    ref.eta = a.command.eta;
    ref.eta_previous = eta_previous_;
    ref.nozzle = a.nozzle;
    ref.nozzle_next = b.nozzle;
    ref.nozzle_ahead = c.nozzle;
    eta_previous_ = a.command.eta;
    if (l0 > 0 || l1 > 0) {
      ref.q[4] += l0;
      ref.eta[3] += (l1 - l0) / T_;
      ref.nozzle.z() += l0;
      ref.nozzle_next.z() += l1;
      ref.nozzle_ahead.z() += l2;
    }
    if (machine_.read(tel_)) {
      estimate_.update(md25_.reading(tel_));
      device_clock_ = tel_.time - machine_.time();  // the encoders' clock against the machine's
    }
    if (vision_) {
      poses_.clear();
      vision_->poll(machine_.time(), estimate_.q().head<3>(), poses_);
      for (TimedPose& m : poses_) {
        m.time += device_clock_;  // the exposure in the clock of the odometry
        estimate_.vision(m);
      }
      const control::PoseFusion::Counts& k = estimate_.fusion().counts();
      if (const std::uint64_t n = k.applied + k.relocalised; n != fused_) {
        const double now = machine_.time();
        if (now - last_fused_ > PrintReport::kVisionGap)
          rep_.vision_gaps.emplace_back(last_fused_, now);
        fused_ = n;
        last_fused_ = now;
      }
    }
    const JointCommand joints = controller_.step(ref, estimate_);
    drivers::MotorCommand cmd = md25_.command(joints);
    cmd.extruder = extruder_.to(b.e - retract_);
    machine_.write(cmd);
    rep_.beta_clamped += static_cast<std::uint64_t>(md25_.clamped());
    machine_.end_period(T_);
    // The nozzle at the end of the period against the plan there; while extruding (or, for a
    // plan without extrusion, always): the true one on the simulator, the measured one (FK
    // of the estimate) on a real robot.
    const std::optional<TrueState> truth = machine_.truth();
    const Eigen::Vector3d nozzle = truth ? truth->nozzle : model_.nozzle(estimate_.q());
    if (truth) {  // the estimate against the truth
      const kinematics::Q qh = estimate_.q();
      const double e = (qh.head<2>() - truth->q.head<2>()).norm();
      const double h = units::wrap_angle(qh[2] - truth->q[2]);
      pose_sum2_ += e * e;
      heading_sum2_ += h * h;
      ++pose_n_;
      rep_.pose_max = std::max(rep_.pose_max, e);
    }
    const bool extruding = a.e > e_before_ + 1e-12;
    if ((every_ && !a.staging) || extruding) err_.add((nozzle - b.nozzle).norm());
    e_before_ = a.e;
    if (fault_.empty() && s_ == 1 && lift_ == 0) watch(a, b, extruding);
    after_lift();
    if (truth_) {
      const auto& q = truth->q;
      truth_->row({truth->time, q[0], q[1], q[2], q[3], q[4], q[5], nozzle.x(), nozzle.y(),
                   nozzle.z(), units::m_to_mm(truth->extruded.value_or(b.e))});
    }
    if (log_) {
      const kinematics::Q qh = estimate_.q();
      const QuasiVelocity& u = joints.eta;
      log_->row({machine_.time(),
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
  Machine& machine_;
  const Operator& op_;
  control::StateEstimator estimate_;
  control::Controller controller_;
  drivers::Md25Interface md25_;
  kinematics::RobotModel model_;
  drivers::Telemetry tel_;
  std::optional<NumberCsv> truth_, log_;
  ErrorStats err_;
  PrintReport rep_;
  QuasiVelocity eta_previous_ = QuasiVelocity::Zero();
  std::deque<PlanPoint> buf_;  // planned periods from the one under way
  double phase_ = 0;           // [periods] the plan's clock, from buf_'s front
  double s_ = 1;               // the plan's clock rate (1: as planned, 0: paused)
  bool pause_ = false, estop_ = false;
  std::string failure_;
  double e_before_ = 0;
  ExtruderSteps extruder_;  // the plan's E, from 0
  std::chrono::steady_clock::time_point wall_start_;
  std::unique_ptr<PoseSource> vision_;
  std::vector<TimedPose> poses_;
  double device_clock_ = 0;  // [s] the telemetry's time less the machine's
  double pose_sum2_ = 0, heading_sum2_ = 0;
  std::uint64_t pose_n_ = 0;
  PrintConfig pc_;
  double z_max_;          // [m] the vertical stroke's top
  double stall_current_;  // [A] motor.stall_current
  double lift_rate_;      // [m/s]
  double lift_ = 0;       // [m] the nozzle lifted above the plan (paused)
  bool lifted_ = false;   // as far as it goes
  double retract_ = 0;    // [m] of filament held back (paused)
  std::string fault_;     // why the print paused by itself ("" unless it did)
  bool fault_told_ = false;
  double over_since_ = -1;  // [s] the following error over its limit since (−1: it is not)
  std::uint64_t taken_ = 0, refused_ = 0;     // camera poses the fusion took and refused
  double last_taken_ = 0, last_refused_ = 0;  // [s]
  std::uint64_t fused_ = 0;  // camera poses taken, as the gaps between them are looked for
  double last_fused_ = 0;    // [s]
};

// `print --sim` in real time: the simulated cameras as `mmprint sim` serves them (MJPEG on
// 127.0.0.1, a free port), read back through the capture code of a real robot's cameras —
// the same path as theirs. Each period gives the cameras the true pose and takes what they
// delivered.
class StreamedCameras final : public PoseSource {
 public:
  StreamedCameras(const Cameras& cameras, const Config& config, const Machine& machine)
      : machine_(machine) {
    Config served = config;
    served.sim.camera.stream_port = 0;  // any free port: never another sim's
    streams_ = cameras.served(served);
    set_pose();  // the cameras run before the capture reads its first frames
    Config read = config;
    read.vision.left.source = streams_->url(0);
    read.vision.right.source = streams_->url(1);
    capture_ = cameras.captured(read);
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
  void set_pose() { streams_->set_pose(machine_.truth()->q.head<3>(), machine_.truth()->time); }
  const Machine& machine_;
  std::unique_ptr<CameraStreams> streams_;
  std::unique_ptr<PoseSource> capture_;
};

}  // namespace

PrintReport print(Plan& job, Machine& machine, const Config& config, const PrintOptions& o,
                  const Operator& op, const std::function<void(const PrintProgress&)>& progress) {
  // The robot stands where the configuration says (the estimate starts there); a plan that
  // starts elsewhere is preceded by the move there, or refused before anything moves.
  const kinematics::Q here = control::Feedforward::initial_q(config);
  std::optional<StartMove> move;
  if (StartMove::needed(here, job.start()))
    move.emplace(job, here, config, o.inputs.empty() ? std::string() : o.inputs.front());
  Plan& plan = move ? static_cast<Plan&>(*move) : job;
  ClosedLoop loop(config, o, machine, op);
  PlanPoint p;
  PrintProgress where;
  for (;;) {
    try {
      if (!plan.next(p)) break;
    } catch (const InputError& e) {
      loop.refuse(e.what());
      break;
    } catch (const Stopped&) {  // a signal woke the reader waiting on its input
      break;                    // the operator's interrupted() says so: stopped at once
    }
    loop.push(p);
    if (progress) {
      where.bytes_read = plan.bytes_read();
      where.line = loop.last_line();
      where.layer = plan.layer();
      where.pausing = loop.pausing();
      where.paused = loop.paused();
      where.fault = loop.fault();
      progress(where);
    }
    if (loop.stopping()) break;
  }
  if (const std::uint64_t line = plan.emergency_line(); line > 0 && !loop.stopping())
    loop.emergency_stop(fmt::format("M112 at line {}: emergency stop", line));
  PrintReport r = loop.finish();
  if (r.stopped) {  // the file's own filament count, and the layer reached
    r.stopped->e += plan.e_origin();
    r.stopped->layer = plan.layer();
  }
  return r;
}

PrintReport simulate(Plan& plan, const Config& config, const PrintOptions& options) {
  const Config start = starting_at(config, plan.start());
  MachineOptions m;
  m.fast = true;
  const Operator op;
  const std::unique_ptr<Machine> machine = make_machine(start, m, op);
  return print(plan, *machine, start, options, op);
}

std::function<std::unique_ptr<PoseSource>(const Machine&)> print_cameras(const Cameras& cameras,
                                                                         const Config& config,
                                                                         bool simulated,
                                                                         bool fast) {
  if (simulated) {
    if (!cameras.simulated) return nullptr;
    return [&cameras, &config, fast](const Machine& m) -> std::unique_ptr<PoseSource> {
      // In real time through the cameras' streams, as a real robot's are read; fast has no
      // real time to stream in: the frames go to the pipeline in process.
      if (!fast) return std::make_unique<StreamedCameras>(cameras, config, m);
      return cameras.simulated(
          config, [&m] { return Eigen::Vector3d(m.truth()->q.head<3>()); }, fast);
    };
  }
  if (!cameras.captured) return nullptr;
  // The cameras before the robot: a camera that cannot be opened stops the print here.
  auto opened = std::make_shared<std::unique_ptr<PoseSource>>(cameras.captured(config));
  return [opened](const Machine&) { return std::move(*opened); };
}

}  // namespace mmprint::runtime
