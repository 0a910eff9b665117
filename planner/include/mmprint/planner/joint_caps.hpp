// What the joints allow the nozzle: Cartesian speed, acceleration and corner limits derived
// through the Jacobian from each joint's velocity and acceleration limit, so that every
// planned motion can be tracked by the inverse kinematics without saturating a joint.
//
// The inverse kinematics (kinematics/dls_ik.hpp) gives the task velocity to the arm — the
// platform's motion costs `weight_v`/`weight_omega` times more — and moves the platform in
// the null space, the arm making up the difference. So the arm joints must be able to follow
// the nozzle on their own: for a nozzle velocity ẋ the arm rates are J_arm⁻¹·ẋ with J_arm the
// three arm columns of J_qv (eq. 9). Their largest value per unit nozzle speed, over every
// horizontal direction and every configuration the strokes allow (the revolute joint's rate
// grows as 1/r_q: the worst case is the shortest reach), gives
//   v_xy ≤ min_i v_i,max / g_i,     a_xy ≤ min_i a_i,max / g_i,
// and likewise for vertical motion (the vertical leadscrew alone). At a corner the nozzle's
// velocity turns within one control period T: the jump v_j·|u_out − u_in| must stay within what
// the joints can change in T, min_i a_i,max·T / g_i. A `margin` below 1 keeps room for the
// arm's share of the platform's own motion and for the closed loop's corrections.
#pragma once

#include <string_view>

#include "mmprint/core/config.hpp"

namespace mmprint::planner {

// Which limit capped a move (for the summary).
enum class CapSource : unsigned char { none, rot_dot, z_dot, r_dot };
std::string_view to_string(CapSource source);

struct JointCaps {
  double v_xy = 1e300, a_xy = 1e300;  // [m/s], [m/s²] horizontal nozzle motion
  double v_z = 1e300, a_z = 1e300;    // [m/s], [m/s²] vertical nozzle motion
  double jump_xy = 1e300;             // [m/s] velocity change allowed in one period
  double jump_z = 1e300;
  CapSource v_xy_source = CapSource::none, a_xy_source = CapSource::none;
  CapSource v_z_source = CapSource::none, a_z_source = CapSource::none;
  CapSource jump_xy_source = CapSource::none, jump_z_source = CapSource::none;

  // From the configuration's geometry, strokes, limits and control rate.
  static JointCaps from_config(const Config& config, double margin = 0.8);
};

}  // namespace mmprint::planner
