mmprint_library(planner
  src/cruise.cpp
  src/lookahead.cpp
  PUBLIC mmprint::core Eigen3::Eigen)
