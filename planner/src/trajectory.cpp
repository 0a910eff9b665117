#include "mmprint/planner/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace mmprint::planner {

Planner::Planner(const Config& c, std::size_t lookahead)
    : lookahead_(lookahead),
      caps_(JointCaps::from_config(c)),
      travel_feed_(c.motion.max_velocity_xy),
      travel_accel_(c.motion.accel_travel) {
  lookahead_.set_limits(c.motion);
  lookahead_.set_joint_caps(caps_);
  lookahead_.set_accel_fraction(0.5);  // the S-curve peaks at twice its mean acceleration
}

void Planner::set_start(const Eigen::Vector3d& nozzle) {
  start_ = position_ = nozzle;
  have_start_ = true;
}

void Planner::add(const Move& m) {
  if (!started_) {
    started_ = true;
    if (have_start_ && (m.start - start_).norm() > 1e-12) {
      Move lead;  // from where the robot stands to where the G-code starts
      lead.start = start_;
      lead.end = m.start;
      lead.feed = travel_feed_;
      lead.accel = travel_accel_;
      lead.e = m.e - m.de;
      lead.line = 0;
      push(lead);
    }
  }
  push(m);
}

void Planner::push(const Move& m) {
  const std::size_t before = lookahead_.queued();
  lookahead_.push(m);
  if (lookahead_.queued() > before) {
    ++stats_.moves;
    stats_.distance += m.length();
  }
  position_ = m.end;
  e_ = m.e;
  drain();
}

void Planner::drain() {
  PlannedMove p;
  while (lookahead_.pop(p)) {
    if (p.slowed_by != CapSource::none) {
      ++stats_.slowed;
      ++stats_.slowed_by[static_cast<int>(p.slowed_by)];
      const SlowedMove s{p.move.line, p.v_cartesian, p.v_max, p.slowed_by};
      auto& w = stats_.worst;
      const auto ratio = [](const SlowedMove& x) { return x.v_max / x.v_cartesian; };
      // Keep the most slowed, one entry per line. A full list whose least slowed entry is
      // slowed as much as this move or more takes nothing from it (an entry of the same line
      // would have to be less slowed than it): the common case, decided without a search.
      const double r = ratio(s);
      if (w.size() < PlannerStats::kWorst || r < worst_threshold_) {
        auto same = std::find_if(w.begin(), w.end(), [&](const SlowedMove& x) { return x.line == s.line; });
        if (same != w.end()) {
          if (r < ratio(*same)) *same = s;
        } else if (w.size() < PlannerStats::kWorst) {
          w.push_back(s);
        } else {
          auto least = std::max_element(w.begin(), w.end(), [&](const SlowedMove& a, const SlowedMove& b) {
            return ratio(a) < ratio(b);
          });
          if (r < ratio(*least)) *least = s;
        }
        if (w.size() == PlannerStats::kWorst) {
          worst_threshold_ = 0;
          for (const SlowedMove& x : w) worst_threshold_ = std::max(worst_threshold_, ratio(x));
        }
      }
    }
    Segment s;
    s.kind = Segment::Kind::move;
    s.plan = p;
    s.law = TimeLaw(p.length, p.v_entry, p.v_exit, p.v_max, p.accel);
    s.duration = s.law.duration();
    s.line = p.move.line;
    ready_.push_back(s);
  }
}

void Planner::barrier() {
  lookahead_.flush();
  drain();
  ++stats_.barriers;
}

void Planner::add(const Action& a) {
  switch (a.kind) {
    case ActionKind::limits:
      lookahead_.set_limits(a.limits);
      break;
    case ActionKind::dwell: {
      barrier();
      if (a.value > 0) {
        Segment s;
        s.kind = Segment::Kind::dwell;
        s.plan.move.start = s.plan.move.end = position_;
        s.plan.move.e = e_;
        s.plan.move.line = a.line;
        s.duration = a.value;
        s.line = a.line;
        stats_.dwell += a.value;
        ready_.push_back(s);
      }
      break;
    }
    case ActionKind::temperature:
      if (a.wait) barrier();
      break;
    case ActionKind::sync:
    case ActionKind::tool_change:
    case ActionKind::motors_off:
    case ActionKind::emergency_stop:
      barrier();
      break;
    default:
      break;  // fans, messages, progress, layer and feature tags do not move anything
  }
}

void Planner::finish() {
  lookahead_.flush();
  drain();
}

bool Planner::pop(Segment& out) {
  if (ready_.empty()) return false;
  out = ready_.front();
  ready_.pop_front();
  return true;
}

Sampler::Sampler(double rate_hz) : rate_(rate_hz) {}

void Sampler::push(const Segment& s) {
  segments_.push_back({end_, s});
  end_ += s.duration;
}

void Sampler::evaluate(const Segment& s, double t0, double t, Sample& out) const {
  const Move& m = s.plan.move;
  out.line = s.line;
  if (s.kind == Segment::Kind::dwell) {
    out.position = m.end;
    out.velocity.setZero();
    out.e = m.e;
    return;
  }
  const PathState st = s.law.at(t - t0);
  const double e0 = m.e - m.de;
  if (s.plan.direction.squaredNorm() > 0) {
    // The end point exactly at the end (no rounding off the G-code's vertex).
    out.position = st.s >= s.plan.length ? m.end : Eigen::Vector3d(m.start + st.s * s.plan.direction);
    out.velocity = st.v * s.plan.direction;
    out.e = st.s >= s.plan.length ? m.e : e0 + m.de * (st.s / s.plan.length);
  } else {  // filament only: the nozzle stands, the filament moves along the law
    out.position = m.end;
    out.velocity.setZero();
    out.e = st.s >= s.plan.length ? m.e : e0 + std::copysign(st.s, m.de);
  }
}

bool Sampler::next(Sample& out) {
  if (done_) return false;
  const double t = static_cast<double>(tick_) / rate_;
  // Segments that end at or before t are done with, except the last known one.
  while (segments_.size() > 1 && segments_[1].first <= t) segments_.pop_front();
  if (t >= end_ || segments_.empty()) {
    if (!finished_) return false;
    // After the end: the state at the end, once.
    out.t = t;
    out.line = 0;
    out.position = start_;
    out.velocity.setZero();
    out.e = 0;
    if (!segments_.empty()) {
      const auto& [t0, s] = segments_.back();
      evaluate(s, t0, t0 + s.duration, out);
      out.velocity.setZero();
    }
    done_ = true;
    ++tick_;
    return true;
  }
  const auto& [t0, s] = segments_.front();
  out.t = t;
  evaluate(s, t0, t, out);
  ++tick_;
  return true;
}

}  // namespace mmprint::planner
