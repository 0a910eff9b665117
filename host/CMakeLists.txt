# The host library holds the commands; the executable is only main(). host/ is the one
# folder that links everything.
# OpenCV only draws `mmprint plot`'s images: core and imgproc, no more. libpng encodes the PNG:
# imgcodecs (like videoio and highgui) would load ~120 more libraries at every start.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)  # AtomicFile's flusher
mmprint_library(host
  src/atomic_file.cpp
  src/check_command.cpp
  src/csv_columns.cpp
  src/diagnostics.cpp
  src/dry_run_command.cpp
  src/job_stats.cpp
  src/joint_plan.cpp
  src/link_commands.cpp
  src/plot_canvas.cpp
  src/plot_command.cpp
  src/plot_kit.cpp
  src/plot_run.cpp
  src/plot_launcher.cpp
  src/print_command.cpp
  src/progress.cpp
  src/signals.cpp
  src/text.cpp
  src/trajectory_csv.cpp
  src/vision_hook.cpp
  PUBLIC mmprint::core mmprint::gcode mmprint::planner mmprint::drivers
  PRIVATE mmprint::control mmprint::sim fmt::fmt yaml-cpp)
target_link_libraries(mmprint_host PRIVATE opencv_core opencv_imgproc PNG::PNG Threads::Threads)
if(MMPRINT_HAVE_SIMAVR)  # --firmware: the bridge firmware's image in an emulated AVR
  target_link_libraries(mmprint_host PRIVATE mmprint::avr)
  target_compile_definitions(mmprint_host PRIVATE MMPRINT_HAVE_SIMAVR=1)
endif()
target_include_directories(mmprint_host SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The command line, compiled once for both executables (CLI11 is headers alone, and slow).
add_library(mmprint_command_line OBJECT command_line.cpp)
target_link_libraries(mmprint_command_line PRIVATE mmprint::host fmt::fmt CLI11::CLI11)
target_compile_definitions(mmprint_command_line PRIVATE MMPRINT_VERSION="${PROJECT_VERSION}")
mmprint_warnings(mmprint_command_line)

add_executable(mmprint main.cpp $<TARGET_OBJECTS:mmprint_command_line>)
target_link_libraries(mmprint PRIVATE mmprint::host fmt::fmt)
set_target_properties(mmprint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# mmprint never calls the drawing code (plot runs in mmprint-plot): --as-needed keeps OpenCV's
# libraries out of its start-up.
target_link_options(mmprint PRIVATE -Wl,--as-needed)
mmprint_warnings(mmprint)

add_executable(mmprint-plot plot_main.cpp)
target_link_libraries(mmprint-plot PRIVATE mmprint::host fmt::fmt)
set_target_properties(mmprint-plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
mmprint_warnings(mmprint-plot)
add_dependencies(mmprint mmprint-plot)  # built together: `mmprint plot` runs it

# mmprint with the cameras (OpenCV's imgproc and calib3d: vision/, drivers/sim_camera):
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
