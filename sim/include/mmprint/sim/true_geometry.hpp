// The simulated robot's own forward kinematics, on its true geometry: the drawing's
// (geometry:) with the offsets of sim.geometry — what the host cannot know, and so what no
// accuracy figure of the host can hide.
//
// Written as the robot is built, frame by frame (not from the host's DH table): the platform's
// frame at its wheel axis' centre on the floor, x forward, heading θ_q; the arm's base in it
// at (−dbase·sin α, −dbase·cos α, hplat) — beside the axis, on the platform's right; the
// revolute joint turning about the base's vertical; the vertical leadscrew lifting the
// carriage by z_q; the horizontal arm reaching out along −y of the carriage (the platform's
// right at rot_q = 0) by r_q + reach, the nozzle ee below its axis.
#pragma once

#include <Eigen/Core>

#include "mmprint/core/config.hpp"

namespace mmprint::sim {

struct TrueGeometry {
  double hplat, dbase, alpha, ee;  // [m, m, rad, m] as in geometry:
  double reach;  // [m] the nozzle's distance from the revolute axis less r_q (0 on the drawing)

  // The drawing's geometry with sim.geometry's offsets.
  static TrueGeometry of(const Config& config);

  // [m] the nozzle in the world for q = [x_q, y_q, θ_q, rot_q, z_q, r_q].
  Eigen::Vector3d nozzle(const Eigen::Matrix<double, 6, 1>& q) const;
};

}  // namespace mmprint::sim
