mmprint_library(control
  src/arm_control.cpp
  src/arm_loads.cpp
  src/closed_loop.cpp
  src/feedforward.cpp
  src/odometry_ekf.cpp
  src/pose_fusion.cpp
  src/platform_law.cpp
  PUBLIC mmprint::core mmprint::kinematics Eigen3::Eigen)
