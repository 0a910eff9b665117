mmprint_library(core
  src/config.cpp
  src/error.cpp
  src/job.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt yaml-cpp)
