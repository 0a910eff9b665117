#include "mmprint/planner/lookahead.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mmprint/planner/cruise.hpp"

namespace mmprint::planner {

namespace {
constexpr std::size_t kReplanEvery = 16;  // moves pushed between passes while nothing is final
}

Lookahead::Lookahead(std::size_t capacity)
    : queue_(std::max<std::size_t>(capacity, 2)), back_(queue_.size()) {}

void Lookahead::set_limits(const MotionLimits& limits) { limits_ = limits; }

void Lookahead::push(const Move& m) {
  PlannedMove p;
  p.move = m;
  const double len = m.length();
  p.length = len > 0 ? len : std::abs(m.de);
  if (p.length <= 0) return;
  if (len > 0) p.direction = (m.end - m.start) / len;
  const Cruise c = cruise_limits(m, len, limits_);
  p.v_max = p.v_cartesian = c.v;
  double accel = c.a;
  if (len > 0) {  // what the joints allow along this direction
    const double xy = p.direction.head<2>().norm();
    const double z = std::abs(p.direction.z());
    const auto limit = [&](double& value, double cap_xy, double cap_z, CapSource s_xy,
                           CapSource s_z, CapSource* source) {
      if (xy * value > cap_xy) {
        value = cap_xy / xy;
        if (source) *source = s_xy;
      }
      if (z * value > cap_z) {
        value = cap_z / z;
        if (source) *source = s_z;
      }
    };
    limit(p.v_max, caps_.v_xy, caps_.v_z, caps_.v_xy_source, caps_.v_z_source, &p.slowed_by);
    limit(accel, caps_.a_xy, caps_.a_z, caps_.a_xy_source, caps_.a_z_source, nullptr);
  }
  p.accel = accel * accel_fraction_;
  if (!(p.v_max > 0) || !(p.accel > 0)) return;  // a limit of zero: nothing can move it

  // The junction with the move before it (queued, or the last one released).
  const PlannedMove* prev =
      count_ > 0 ? &at(count_ - 1) : (have_released_ ? &last_released_ : nullptr);
  double v2 = 0;
  if (prev != nullptr && len > 0 && prev->direction.squaredNorm() > 0) {
    const double cos_theta = -prev->direction.dot(p.direction);
    const double vmax2 = std::min(p.v_max * p.v_max, prev->v_max * prev->v_max);
    if (cos_theta < -0.999999) {
      v2 = vmax2;  // straight on
    } else if (cos_theta < 0.999999) {
      const double sin_half = std::sqrt(0.5 * (1 - cos_theta));
      const double tan_half = sin_half / std::sqrt(0.5 * (1 + cos_theta));
      const double a = std::min(p.accel, prev->accel);
      const double jd = limits_.junction_deviation;
      v2 = std::min({a * jd * sin_half / (1 - sin_half), 0.5 * p.length * tan_half * p.accel,
                     0.5 * prev->length * tan_half * prev->accel, vmax2});
    }  // else a reversal: stop
    // The joints turn the velocity within one control period: its jump must be within theirs.
    const Eigen::Vector3d du = p.direction - prev->direction;
    const double jxy = du.head<2>().norm(), jz = std::abs(du.z());
    if (jxy > 1e-12) v2 = std::min(v2, (caps_.jump_xy / jxy) * (caps_.jump_xy / jxy));
    if (jz > 1e-12) v2 = std::min(v2, (caps_.jump_z / jz) * (caps_.jump_z / jz));
  }
  p.junction_v2 = v2;

  if (count_ == queue_.size())  // a full queue always has a final move to pop first
    throw std::logic_error("planner::Lookahead::push: pop() the final moves first");
  at(count_) = p;
  ++count_;
  flushed_ = false;
  if (++pushed_since_plan_ >= kReplanEvery || count_ == queue_.size()) plan();
}

void Lookahead::flush() {
  flushed_ = true;
  plan();
}

void Lookahead::plan() {
  pushed_since_plan_ = 0;
  const std::size_t n = count_;
  if (n == 0) {
    final_ = 0;
    return;
  }
  // Backward: the fastest entry from which each move can still stop by the end of the queue.
  std::size_t final_count = flushed_ ? n : 0;
  double next_v2 = 0;  // entry speed² of the move after i (0: at rest after the last one)
  std::vector<double>& back = back_;  // sized to the capacity: no allocation here
  for (std::size_t k = n; k-- > 0;) {
    PlannedMove& p = at(k);
    const double reach = next_v2 + 2 * p.accel * p.length;
    const double entry = std::min(p.junction_v2, reach);
    back[k] = entry;
    if (final_count == 0 && k > 0 && p.junction_v2 <= reach) final_count = k;  // capped by itself
    next_v2 = entry;
  }
  // The queue full: its oldest move goes now, planned for a stop at the end.
  if (n == queue_.size()) final_count = std::max<std::size_t>(final_count, 1);
  // Forward: from the speed the last released move left at, as fast as each move allows.
  const double left = have_released_ ? last_released_.v_exit : 0.0;
  double v2 = std::min(back[0], left * left);
  for (std::size_t k = 0; k < n; ++k) {
    PlannedMove& p = at(k);
    p.v_entry = std::sqrt(v2);
    const double next = k + 1 < n ? back[k + 1] : 0.0;
    v2 = std::min(v2 + 2 * p.accel * p.length, next);
    p.v_exit = std::sqrt(v2);
  }
  final_ = final_count;
}

bool Lookahead::pop(PlannedMove& out) {
  if (final_ == 0) return false;
  out = at(0);
  head_ = (head_ + 1) % queue_.size();
  --count_;
  --final_;
  last_released_ = out;
  have_released_ = true;
  return true;
}

}  // namespace mmprint::planner
