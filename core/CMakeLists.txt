find_package(Threads REQUIRED)  # AtomicFile's flusher, SideBySide
mmprint_library(core
  src/atomic_file.cpp
  src/config.cpp
  src/csv_columns.cpp
  src/error.cpp
  src/text.cpp
  src/job.cpp
  src/line_reader.cpp
  src/progress.cpp
  src/side_by_side.cpp
  src/stop.cpp
  PUBLIC Eigen3::Eigen mmprint::kinematics_config mmprint::drivers_config mmprint::control_config
         mmprint::sim_config mmprint::vision_config mmprint::gcode_config mmprint::planner_config
         mmprint::runtime_config Threads::Threads
  PRIVATE fmt::fmt yaml-cpp)
