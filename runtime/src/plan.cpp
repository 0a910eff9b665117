#include "mmprint/runtime/plan.hpp"

#include <fmt/format.h>

#include "mmprint/control/arm_loads.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/core/units.hpp"
#include "mmprint/runtime/job_bounds.hpp"

namespace mmprint::runtime {

GcodePlan::GcodePlan(gcode::Reader& reader, const Config& config, bool thesis_method)
    : reader_(reader),
      config_(config),
      feedforward_(config, thesis_method),
      planner_(config),
      sampler_(config.control.rate_hz),
      // The nozzle's vertical reach: the vertical leadscrew alone sets its height (z = z_q +
      // hplat − ee). A move beyond it cannot be printed by any motion of the robot.
      z_low_(config.limits.z_q[0] + config.geometry.hplat - config.geometry.ee),
      z_high_(config.limits.z_q[1] + config.geometry.hplat - config.geometry.ee) {
  planner_.set_start(feedforward_.nozzle());
  sampler_.set_start(feedforward_.nozzle());
}

void GcodePlan::take(const gcode::Item& item) {
  if (item.type == gcode::Item::Type::move) {
    const Move& m = item.move;
    if (m.end.z() < z_low_ - 1e-9 || m.end.z() > z_high_ + 1e-9)
      throw InputError(
          {reader_.name(), m.line, 1},
          fmt::format("the nozzle cannot reach z = {:.3f} mm (world): the vertical "
                      "leadscrew gives {:.3f} … {:.3f} mm (limits.z_q, "
                      "geometry.hplat − geometry.ee, part.origin)",
                      units::m_to_mm(m.end.z()), units::m_to_mm(z_low_), units::m_to_mm(z_high_)));
    planner_.add(m);
    return;
  }
  const Action& a = item.action;
  if (a.kind == ActionKind::layer_change) ++layer_;
  if (a.kind == ActionKind::emergency_stop) {
    m112_ = a.line;  // the job ends here: what came before it runs, then every motor stops
    return;
  }
  planner_.add(a);
}

bool GcodePlan::next(PlanPoint& out) {
  // Each stage takes from the one before when it has nothing to give: the sampler the
  // planner's segments, the planner the reader's items; the timeline ends only once the
  // planner has given its last segment.
  for (;;) {
    if (sampler_.next(next_)) {
      const bool emitted = have_now_;
      if (emitted) emit(now_, next_, out);
      now_ = next_;
      have_now_ = true;
      if (emitted) return true;
      continue;
    }
    planner::Segment segment;
    if (planner_.pop(segment)) {
      sampler_.push(segment);
      continue;
    }
    if (!read_all_) {
      if (const gcode::Item* item = m112_ > 0 ? nullptr : reader_.next()) {
        take(*item);
      } else {
        planner_.finish();
        read_all_ = true;
      }
      continue;
    }
    if (!sampler_.done()) {
      sampler_.finish();  // its one sample at the end, then done
      continue;
    }
    if (!have_now_ || stood_) return false;
    emit(now_, now_, out);  // the last period: standing at the end
    stood_ = true;
    return true;
  }
}

void GcodePlan::emit(const planner::Sample& a, const planner::Sample& b, PlanPoint& out) {
  const control::FeedforwardStep& st = feedforward_.step(a.position, b.position);
  out.t = a.t;
  out.line = a.line;
  out.nozzle = a.position;
  out.nozzle_fk = st.nozzle;
  out.e = a.e;
  out.q = st.q;
  out.command = st.command;
  out.ik = st.ik.status;
  out.ik_error = st.ik.error;
  out.leash = feedforward_.leash_point();
  if (out.t > config_.gcode.max_job_duration)
    throw InputError({reader_.name(), out.line, 1},
                     job_too_long(out.t, config_.gcode.max_job_duration));
}

JointPlan::JointPlan(planner::JointTrajectory trajectory, const Config& config)
    : trajectory_(std::move(trajectory)),
      model_(config.geometry),
      dynamics_(config.dynamics),
      period_(1 / config.control.rate_hz),
      start_(trajectory_.at(0)) {}

bool JointPlan::next(PlanPoint& out) {
  planner::JointSample s;
  if (!trajectory_.next(s)) return false;
  out.t = s.t;
  out.line = s.line;
  out.q = s.q;
  out.nozzle = out.nozzle_fk = model_.nozzle(s.q);  // planned in joint space
  out.e = 0;
  const Eigen::Vector3d rates = s.eta.tail<3>();
  out.command = {s.eta, control::arm_loads(dynamics_, s.q.tail<3>(), rates,
                                           (rates - eta_before_.tail<3>()) * (1 / period_))};
  eta_before_ = s.eta;
  return true;
}

Config starting_at(const Config& config, const kinematics::Q& start) {
  Config c = config;
  c.platform.initial_pose = start.head<3>();
  c.platform.initial_arm = start.tail<3>();
  return c;
}

}  // namespace mmprint::runtime
