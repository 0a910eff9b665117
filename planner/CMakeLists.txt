mmprint_library(planner
  src/cruise.cpp
  src/joint_caps.cpp
  src/joint_trajectory.cpp
  src/lookahead.cpp
  src/time_law.cpp
  src/trajectory.cpp
  PUBLIC mmprint::core Eigen3::Eigen
  PRIVATE mmprint::kinematics fmt::fmt)
