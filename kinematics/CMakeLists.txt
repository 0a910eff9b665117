mmprint_library(kinematics
  src/dh_chain.cpp
  src/dls_ik.cpp
  src/newton_euler.cpp
  src/platform_guide.cpp
  src/robot_model.cpp
  PUBLIC mmprint::core Eigen3::Eigen)
