mmprint_library(control
  src/arm_control.cpp
  src/feedforward.cpp
  src/motor_model.cpp
  src/odometry_ekf.cpp
  src/platform_law.cpp
  PUBLIC mmprint::core mmprint::kinematics Eigen3::Eigen)
