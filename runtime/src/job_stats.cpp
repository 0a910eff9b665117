#include "mmprint/runtime/job_stats.hpp"

#include <algorithm>
#include <cmath>

#include "mmprint/planner/cruise.hpp"

namespace mmprint::runtime {

namespace {

// Time to cover `d` starting at v0 and ending at v1 with cruise speed v and acceleration a
// (v0, v1 <= v and reachable from each other within d). Written with one division by a and
// one by v: this runs once per move.
double trapezoid(double d, double v0, double v, double v1, double a) {
  if (d <= 0) return 0;
  if (a <= 0) return d / v;
  const double inv_a = 1 / a;
  const double ramps = (2 * v * v - v0 * v0 - v1 * v1) * 0.5 * inv_a;  // both ramps' length
  if (ramps <= d) return (2 * v - v0 - v1) * inv_a + (d - ramps) / v;
  // No cruise: the peak speed vp where the two ramps meet.
  const double vp = std::sqrt(std::max(0.0, a * d + 0.5 * (v0 * v0 + v1 * v1)));
  return (2 * vp - v0 - v1) * inv_a;
}

}  // namespace

void TimeEstimate::add(const Move& m, const MotionLimits& lim) { add(m, m.length(), lim); }

void TimeEstimate::add(const Move& m, double len, const MotionLimits& lim) {
  Piece p;
  const planner::Cruise c = planner::cruise_limits(m, len, lim);
  p.v = c.v;
  p.a = c.a;
  if (len > 0) {
    p.nozzle = true;
    p.length = len;
    p.dir = (m.end - m.start) / len;
  } else {
    p.length = std::abs(m.de);
  }
  if (p.length <= 0 || p.v <= 0) return;

  // Junction speed with the previous move: the centripetal model of junction deviation,
  // v² = a·δ·sin(θ/2) / (1 − sin(θ/2)), θ the angle between the two directions' reversal.
  double junction2 = 0;
  if (pending_ && pending_->nozzle && p.nozzle) {
    const Piece& q = *pending_;
    const double cos_theta = -q.dir.dot(p.dir);
    if (cos_theta < 0.999999) {
      const double sin_half = std::sqrt(std::max(0.0, 0.5 * (1 - cos_theta)));
      junction2 = sin_half > 0.999999 ? 1e18 : std::min(q.a, p.a) * jd_ * sin_half / (1 - sin_half);
    }
    // At most either cruise speed, and reachable within the previous piece from its entry.
    junction2 = std::min({junction2, q.v * q.v, p.v * p.v, q.entry2 + 2 * q.a * q.length});
  }
  close(junction2);
  jd_ = lim.junction_deviation;
  p.entry2 = junction2;
  pending_ = p;
}

void TimeEstimate::close(double exit2) {
  if (!pending_) return;
  const Piece& p = *pending_;
  // Keep the two ends reachable from each other within the piece.
  const double ramp = 2 * p.a * p.length;
  const double entry2 = std::min(p.entry2, exit2 + ramp);
  exit2 = std::min(exit2, entry2 + ramp);
  estimate_ += trapezoid(p.length, std::sqrt(entry2), p.v, std::sqrt(exit2), p.a);
  lower_ += p.length / p.v;
  upper_ += trapezoid(p.length, 0, p.v, 0, p.a);
  pending_.reset();
}

void TimeEstimate::finish() { close(0); }

std::uint64_t JobStats::moves() const {
  std::uint64_t n = 0;
  for (auto c : moves_by_kind) n += c;
  return n;
}

void JobStats::add(const Move& m) {
  ++moves_by_kind[static_cast<std::size_t>(m.kind)];
  if (m.source == MoveSource::arc) ++arc_chords;
  const double len = m.length();
  if (m.kind == MoveKind::extrude) {
    extrude_distance += len;
    if (!extruding_) {  // an extruding run starts here; later moves start where one ended
      box_min = box_min.cwiseMin(m.start);
      box_max = box_max.cwiseMax(m.start);
    }
    box_min = box_min.cwiseMin(m.end);
    box_max = box_max.cwiseMax(m.end);
  } else {
    travel_distance += len;
  }
  extruding_ = m.kind == MoveKind::extrude;
  if (m.de > 0) filament_pushed += m.de;
  if (m.de < 0) filament_retracted -= m.de;
  filament_net = m.e;
  time.add(m, len, limits);
}

void JobStats::add(const Action& a) {
  switch (a.kind) {
    case ActionKind::dwell:
      time.add_dwell(a.value);
      break;
    case ActionKind::layer_change:
      (a.inferred ? layers_inferred : layers_tagged)++;
      break;
    case ActionKind::temperature:
      if (std::isfinite(a.value) && a.value > 0) {
        auto& t = a.heater == Heater::bed ? bed_target : hotend_target;
        t = std::max(t.value_or(0.0), a.value);
      }
      break;
    case ActionKind::emergency_stop:
      emergency_stop = true;
      emergency_line = a.line;
      break;
    case ActionKind::limits:
      limits = a.limits;
      break;
    default:
      break;
  }
}

}  // namespace mmprint::runtime
