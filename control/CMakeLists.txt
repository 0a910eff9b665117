mmprint_library(control
  src/feedforward.cpp
  src/motor_model.cpp
  PUBLIC mmprint::core mmprint::kinematics Eigen3::Eigen)
