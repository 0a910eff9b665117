// Joint-space trajectory files (examples/thesis-trajectory.yaml): what they hold and how
// `mmprint dry-run` reads them.
//
//   trajectory: joint-space
//   start: {rot_q: 0, z_q: 0.05, r_q: 0.15}   # optional; the platform from initial_pose
//   pieces:
//     - {hold: 5}                             # stand still for 5 s
//     - {duration: 10, forward: 0.10}         # [m] along the heading
//     - {duration: 10, turn: 0.1745}          # [rad]
//     - {duration: 10, rot_q: 0.25, z_q: 0.02, r_q: 0.02}   # changes [rad, m, m]
#pragma once

#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/planner/joint_trajectory.hpp"

namespace mmprint::runtime {

// True when the file says `trajectory: joint-space` (by its extension first: .yaml/.yml).
bool is_joint_plan_file(const std::string& path);

// Reads the file against the configuration (the start pose, the rate); throws InputError
// naming FILE:LINE:COL for anything malformed, and for a piece that would pass a limit.
planner::JointTrajectory load_joint_plan(const std::string& path, const Config& config);
// The same from the file's text (`name` for the messages).
planner::JointTrajectory parse_joint_plan(const std::string& text, const std::string& name,
                                          const Config& config);

}  // namespace mmprint::runtime
