# The host library holds the commands; the executable is only main(). host/ is the one
# folder that links everything.
mmprint_library(host
  src/atomic_file.cpp
  src/check_command.cpp
  src/diagnostics.cpp
  src/job_stats.cpp
  src/progress.cpp
  src/signals.cpp
  src/text.cpp
  PUBLIC mmprint::core mmprint::gcode
  PRIVATE mmprint::planner fmt::fmt)

add_executable(mmprint main.cpp)
target_link_libraries(mmprint PRIVATE mmprint::host fmt::fmt CLI11::CLI11)
target_compile_definitions(mmprint PRIVATE MMPRINT_VERSION="${PROJECT_VERSION}")
set_target_properties(mmprint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
mmprint_warnings(mmprint)
