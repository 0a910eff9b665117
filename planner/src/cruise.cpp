#include "mmprint/planner/cruise.hpp"

#include <algorithm>
#include <cmath>

namespace mmprint::planner {

Cruise cruise_limits(const Move& m, double len, const MotionLimits& lim) {
  Cruise c;
  if (len > 0) {
    const Eigen::Vector3d dir = (m.end - m.start) / len;
    const double xy = std::sqrt(dir.x() * dir.x() + dir.y() * dir.y());
    const double z = std::abs(dir.z());
    double v = m.feed;
    double a = m.accel > 0 ? m.accel : lim.max_accel_xy;
    if (xy * v > lim.max_velocity_xy) v = lim.max_velocity_xy / xy;
    if (xy * a > lim.max_accel_xy) a = lim.max_accel_xy / xy;
    if (z * v > lim.max_velocity_z) v = lim.max_velocity_z / z;
    if (z * a > lim.max_accel_z) a = lim.max_accel_z / z;
    if (m.de != 0) {
      const double ratio = std::abs(m.de) / len;  // filament per metre of path
      if (ratio * v > lim.max_velocity_e) v = lim.max_velocity_e / ratio;
      if (ratio * a > lim.max_accel_e) a = lim.max_accel_e / ratio;
    }
    c.v = v;
    c.a = a;
  } else {
    c.v = std::min(m.feed, lim.max_velocity_e);
    c.a = std::min(m.accel > 0 ? m.accel : lim.max_accel_e, lim.max_accel_e);
  }
  return c;
}

}  // namespace mmprint::planner
