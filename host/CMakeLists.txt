# The host library holds the commands; the executable is only main(). host/ is the one
# folder that links everything but the plots (plot/, mmprint-plot's alone).
mmprint_library(host
  src/check_command.cpp
  src/dry_run_command.cpp
  src/hand_over.cpp
  src/link_commands.cpp
  src/plot_launcher.cpp
  src/print_command.cpp
  src/signals.cpp
  PUBLIC mmprint::core mmprint::runtime mmprint::plot_options
  PRIVATE fmt::fmt yaml-cpp)
# host/src/console.hpp, shared by the commands and the command line
target_include_directories(mmprint_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The command line, compiled once for both executables (CLI11 is headers alone, and slow).
add_library(mmprint_command_line OBJECT command_line.cpp)
target_link_libraries(mmprint_command_line PRIVATE mmprint::host fmt::fmt CLI11::CLI11)
target_compile_definitions(mmprint_command_line PRIVATE MMPRINT_VERSION="${PROJECT_VERSION}")
mmprint_warnings(mmprint_command_line)

add_executable(mmprint main.cpp $<TARGET_OBJECTS:mmprint_command_line>)
target_link_libraries(mmprint PRIVATE mmprint::host fmt::fmt)
set_target_properties(mmprint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# --as-needed: no library that mmprint does not call loads at its start-up.
target_link_options(mmprint PRIVATE -Wl,--as-needed)
mmprint_warnings(mmprint)

add_dependencies(mmprint mmprint-plot)  # built together: `mmprint plot` runs it (plot/)

# mmprint with the cameras (OpenCV's imgproc and calib3d: vision/, sim/camera):
# `mmprint print` runs it when a print uses them, so that no other command loads OpenCV.
# calibrate_cameras.cpp is its command alone (mmprint hands it over).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
add_executable(mmprint-vision vision_main.cpp calibrate_cameras.cpp
                              $<TARGET_OBJECTS:mmprint_command_line>)
target_link_libraries(mmprint-vision PRIVATE mmprint::host mmprint::sim_camera mmprint::camera fmt::fmt
                                             opencv_imgcodecs opencv_calib3d)
set_target_properties(mmprint-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
mmprint_warnings(mmprint-vision)
add_dependencies(mmprint mmprint-vision)  # built together: `mmprint print` runs it
