#include "mmprint/runtime/plan.hpp"

#include <fmt/format.h>

#include <algorithm>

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

void GcodePlan::resume_from(const ResumePoint& point, double lift, double prime) {
  resume_ = point;
  lift_ = lift;
  prime_ = prime;
}

void GcodePlan::approach(const Eigen::Vector3d& at, double e_at, std::uint64_t line) {
  // Up from where the nozzle is, across above the point, down onto it, the filament primed:
  // the plan's e counts from before the prime.
  e_origin_ = e_at - prime_;
  const Eigen::Vector3d from = feedforward_.nozzle();
  const double safe = std::min(z_high_, std::max(from.z(), at.z() + lift_));
  Move m;
  m.kind = MoveKind::travel;
  m.e = e_origin_;
  m.feed = 0.5 * config_.motion.max_velocity_xy;
  m.accel = config_.motion.accel_travel;
  m.line = line;
  const Eigen::Vector3d path[4] = {from, {from.x(), from.y(), safe}, {at.x(), at.y(), safe}, at};
  for (int i = 0; i < 3; ++i) {
    if ((path[i + 1] - path[i]).norm() < 1e-9) continue;
    m.start = path[i];
    m.end = path[i + 1];
    planner_.add(m);
  }
  if (prime_ > 0) {
    m.kind = MoveKind::unretract;
    m.start = m.end = at;
    m.de = prime_;
    m.e = e_at;
    m.feed = config_.gcode.retraction.unretract_speed;
    m.accel = config_.motion.accel_retract;
    planner_.add(m);
  }
}

void GcodePlan::take(const gcode::Item& item) {
  if (resume_ && item.type == gcode::Item::Type::move) {
    const Move& m = item.move;
    if (m.line < resume_->line) return;  // read as the machine would, not moved
    // The move of the line under way that holds the point (an arc's chords share a line: the
    // ones before it are done) goes on from there with the rest of its filament; with no
    // point (--from-line), the line's first move from its start.
    const bool inside = resume_->exact && m.line == resume_->line;
    if (inside) {
      const Eigen::Vector3d d = m.end - m.start;
      const double f =
          d.squaredNorm() > 0
              ? std::clamp((resume_->nozzle - m.start).dot(d) / d.squaredNorm(), 0.0, 1.0)
              : 0.0;
      if ((m.start + f * d - resume_->nozzle).norm() > 1e-5) return;
    }
    Move first = m;
    const Eigen::Vector3d at = inside ? resume_->nozzle : m.start;
    const double e_at = inside ? resume_->e : m.e - m.de;
    first.start = at;
    first.de = m.e - e_at;
    const std::uint64_t line = resume_->line;
    resume_.reset();
    approach(at, e_at, line);
    take(gcode::Item{gcode::Item::Type::move, first, {}});
    return;
  }
  if (resume_ && item.type == gcode::Item::Type::action) {
    // Before the point: what sets the machine's state goes on (heaters, fans, limits, tools,
    // an M112); waits, dwells and messages of the lines skipped do not.
    const ActionKind k = item.action.kind;
    if (k == ActionKind::layer_change) ++layer_;
    if (k != ActionKind::temperature && k != ActionKind::fan && k != ActionKind::limits &&
        k != ActionKind::tool_change && k != ActionKind::emergency_stop)
      return;
  }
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
        if (resume_)
          throw InputError({reader_.name(), resume_->line, 1},
                           "the job cannot go on from here: the file has no move at or after "
                           "this line");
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
  out.e = a.e - e_origin_;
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
