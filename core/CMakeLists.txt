add_library(mmprint_core
  src/config.cpp
  src/error.cpp
  src/job.cpp)
add_library(mmprint::core ALIAS mmprint_core)
target_include_directories(mmprint_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mmprint_core PUBLIC Eigen3::Eigen PRIVATE fmt::fmt yaml-cpp)
mmprint_warnings(mmprint_core)
