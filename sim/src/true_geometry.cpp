#include "mmprint/sim/true_geometry.hpp"

#include <Eigen/Geometry>

namespace mmprint::sim {

TrueGeometry TrueGeometry::of(const Config& c) {
  const Geometry& g = c.geometry;
  const SimGeometry& d = c.sim.geometry;
  return {g.hplat + d.hplat, g.dbase + d.dbase, g.alpha + d.alpha, g.ee + d.ee, d.reach};
}

Eigen::Vector3d TrueGeometry::nozzle(const Eigen::Matrix<double, 6, 1>& q) const {
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  const Eigen::Isometry3d world_platform =
      Translation3d(q[0], q[1], 0) * AngleAxisd(q[2], Vector3d::UnitZ());
  const Eigen::Isometry3d platform_base =
      Eigen::Isometry3d(Translation3d(-dbase * std::sin(alpha), -dbase * std::cos(alpha), hplat));
  const Eigen::Isometry3d base_carriage =
      AngleAxisd(q[3], Vector3d::UnitZ()) * Translation3d(0, 0, q[4]);
  const Vector3d carriage_nozzle(0, -(q[5] + reach), -ee);
  return world_platform * platform_base * base_carriage * carriage_nozzle;
}

}  // namespace mmprint::sim
