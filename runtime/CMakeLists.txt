# The pipeline from a job to a device, shared by every command: the plan (G-code or a joint
# plan, to the robot's planned periods), the machines (the simulated plant, a bridge on a
# serial port), the executive of the closed loop, the dry run, the replay, `mmprint sim`'s
# server — and what they write. Nothing here prints, reads a key or exits: host/ does.
mmprint_library(runtime
  src/diagnostics.cpp
  src/dry_run.cpp
  src/error_stats.cpp
  src/job_bounds.cpp
  src/job_stats.cpp
  src/joint_plan.cpp
  src/machine.cpp
  src/moves_csv.cpp
  src/plan.cpp
  src/plan_review.cpp
  src/print.cpp
  src/replay.cpp
  src/resume.cpp
  src/sim_bridge.cpp
  src/sim_server.cpp
  src/start_move.cpp
  src/trajectory_csv.cpp
  PUBLIC mmprint::core mmprint::gcode mmprint::planner mmprint::kinematics mmprint::control
         mmprint::drivers mmprint::sim
  PRIVATE mmprint::avr fmt::fmt yaml-cpp)
