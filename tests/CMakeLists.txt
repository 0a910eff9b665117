find_package(GTest REQUIRED)
include(GoogleTest)

add_library(mmprint_testing STATIC testing.cpp)
target_include_directories(mmprint_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mmprint_testing PUBLIC mmprint::gcode mmprint::core GTest::gtest fmt::fmt)
target_compile_definitions(mmprint_testing PUBLIC
  MMPRINT_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MMPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The suites' own code at -O1 in an optimised build (what they test, the libraries, keeps the
# build's -O3): GoogleTest's macros compile in two thirds of the time (measured on six suites:
# 29 s of CPU at -O3, 20 s at -O1).
set(_suite_optimisation $<$<OR:$<CONFIG:Release>,$<CONFIG:RelWithDebInfo>>:-O1>)
target_compile_options(mmprint_testing PRIVATE ${_suite_optimisation})

# mmprint_test(NAME [SERIAL] src...): a GoogleTest suite, each test a ctest; a GTEST_SKIP counts
# as skipped, not passed. SERIAL: its tests run alone (they measure real time).
function(mmprint_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE mmprint_testing mmprint::host GTest::gtest_main fmt::fmt)
  target_compile_options(${name} PRIVATE ${_suite_optimisation})
  mmprint_warnings(${name})
  set(_serial FALSE)
  if(ARG_SERIAL)
    set(_serial TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" RUN_SERIAL ${_serial})
endfunction()

mmprint_test(test_lexer test_lexer.cpp)
mmprint_test(test_interpreter test_interpreter.cpp)
mmprint_test(test_arcs test_arcs.cpp)
mmprint_test(test_golden test_golden.cpp)
mmprint_test(test_config test_config.cpp)
mmprint_test(test_job_stats test_job_stats.cpp)
mmprint_test(test_plan_review test_plan_review.cpp)
mmprint_test(test_resume test_resume.cpp)
mmprint_test(test_parts test_parts.cpp)
mmprint_test(test_kinematics test_kinematics.cpp)
target_link_libraries(test_kinematics PRIVATE mmprint::kinematics)
# The forward kinematics and the Jacobian against orocos KDL (liborocos-kdl-dev), the host's
# and the plant's.
find_package(orocos_kdl REQUIRED)
mmprint_test(test_kinematics_kdl test_kinematics_kdl.cpp)
target_include_directories(test_kinematics_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(test_kinematics_kdl PRIVATE mmprint::kinematics mmprint::sim
                                                  ${orocos_kdl_LIBRARIES})
mmprint_test(test_dls_ik test_dls_ik.cpp)
target_link_libraries(test_dls_ik PRIVATE mmprint::kinematics)
mmprint_test(test_lookahead test_lookahead.cpp)
target_link_libraries(test_lookahead PRIVATE mmprint::planner)
mmprint_test(test_distribution test_distribution.cpp)
target_link_libraries(test_distribution PRIVATE mmprint::kinematics)
mmprint_test(test_dynamics test_dynamics.cpp)
target_link_libraries(test_dynamics PRIVATE mmprint::kinematics)
mmprint_test(test_plot test_plot.cpp)
# The PNG read back by OpenCV's decoder, not by the library that wrote it.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
target_link_libraries(test_plot PRIVATE mmprint::plot opencv_core opencv_imgcodecs)
mmprint_test(test_time_law test_time_law.cpp)
target_link_libraries(test_time_law PRIVATE mmprint::planner)
mmprint_test(test_planner test_planner.cpp)
target_link_libraries(test_planner PRIVATE mmprint::planner mmprint::control)
mmprint_test(test_trajectory_csv test_trajectory_csv.cpp)
mmprint_test(test_replay test_replay.cpp)
mmprint_test(test_pty test_pty.cpp)
target_link_libraries(test_pty PRIVATE mmprint::sim)
mmprint_test(test_md25_interface test_md25_interface.cpp)
target_link_libraries(test_md25_interface PRIVATE mmprint::control mmprint::drivers)
mmprint_test(test_sim_md25 test_sim_md25.cpp)
target_link_libraries(test_sim_md25 PRIVATE mmprint::sim)
mmprint_test(test_sim_robot test_sim_robot.cpp)
target_link_libraries(test_sim_robot PRIVATE mmprint::sim mmprint::kinematics)
mmprint_test(test_platform_control test_platform_control.cpp)
target_link_libraries(test_platform_control PRIVATE mmprint::control)
mmprint_test(test_arm_control test_arm_control.cpp)
target_link_libraries(test_arm_control PRIVATE mmprint::control)
mmprint_test(test_print_sim test_print_sim.cpp)
target_link_libraries(test_print_sim PRIVATE mmprint::control)
mmprint_test(test_protocol test_protocol.cpp)
target_link_libraries(test_protocol PRIVATE mmprint::protocol)
mmprint_test(test_session test_session.cpp)
target_link_libraries(test_session PRIVATE mmprint::protocol)
mmprint_test(test_bridge_link test_bridge_link.cpp)
target_link_libraries(test_bridge_link PRIVATE mmprint::drivers mmprint::protocol)
# The protocol's sources must build for the bridge's AVRs too: avr-g++ (Debian's gcc-avr 5.4)
# for the Uno's ATmega328P and the Mega's ATmega2560, every warning an error. Without avr-g++
# the test fails and says what to install: a skipped check would hide a missing package.
find_program(MMPRINT_AVR_GXX avr-g++)
add_test(NAME protocol_builds_for_avr
         COMMAND ${PROJECT_SOURCE_DIR}/protocol/avr_build_check.sh "${MMPRINT_AVR_GXX}"
                 ${PROJECT_SOURCE_DIR}/protocol ${CMAKE_CURRENT_BINARY_DIR}/avr)
# The bridge firmware builds for both Arduinos and fits (firmware/build.sh).
add_test(NAME firmware_builds
         COMMAND ${PROJECT_SOURCE_DIR}/firmware/build.sh ${CMAKE_CURRENT_BINARY_DIR}/firmware
                 "${MMPRINT_AVR_GXX}")
# … and firmware/README.md quotes its size as built.
set_tests_properties(firmware_builds PROPERTIES ENVIRONMENT
                     "QUOTED=${PROJECT_SOURCE_DIR}/firmware/README.md")
# What each folder may not do (docs/architecture.md), checked on the sources.
add_test(NAME layout COMMAND ${PROJECT_SOURCE_DIR}/tests/check_layout.sh ${PROJECT_SOURCE_DIR})
mmprint_test(test_cli test_cli.cpp)
target_compile_definitions(test_cli PRIVATE MMPRINT_BINARY="$<TARGET_FILE:mmprint>")
add_dependencies(test_cli mmprint)

# The independent checker (MMCHECK, written apart from this project) on parts
# sliced by real slicers and on the golden cases: every G-code vertex reproduced, in order,
# and the filament total. Skipped where the checker or PyYAML is not there.
set(MMCHECK "${PROJECT_SOURCE_DIR}/../shared/checks/mmcheck.py" CACHE FILEPATH
    "The independent contract checker")
file(GLOB _golden_parts ${CMAKE_CURRENT_SOURCE_DIR}/gcode/*.gcode)
# Where the reference deliberately differs (its docstring says so), the golden file decides:
#   actions: M112 ends the job here, ref_path goes on; firmware_retract: ref_path ignores
#   G10/G11, which do move filament; format_details: ref_path runs past the closing '%'.
list(FILTER _golden_parts EXCLUDE REGEX "/(actions|firmware_retract|format_details)\\.gcode$")
set(_parts ${PROJECT_SOURCE_DIR}/examples/parts/cube20.gcode
           ${CMAKE_CURRENT_SOURCE_DIR}/parts/cube20_slic3r.gcode
           ${CMAKE_CURRENT_SOURCE_DIR}/parts/cube20_cura.gcode ${_golden_parts})
foreach(part ${_parts})
  get_filename_component(stem ${part} NAME_WE)
  add_test(NAME mmcheck_moves.${stem}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mmcheck_moves.sh $<TARGET_FILE:mmprint> ${MMCHECK}
                   ${part} ${CMAKE_CURRENT_BINARY_DIR}/mmcheck_${stem}.csv)
  set_tests_properties(mmcheck_moves.${stem} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# The trajectory CSV of `mmprint dry-run` on parts from three slicers: the independent checker (FK,
# tracking, path, coverage, eq. 6, limits, β, filament) and the line-by-line checker beside
# this file. The shared parts whose paths turn back on themselves get the second alone.
set(_dryrun_parts ${CMAKE_CURRENT_SOURCE_DIR}/parts/ring_prusa_dryrun.gcode
                  ${CMAKE_CURRENT_SOURCE_DIR}/parts/ring_slic3r_dryrun.gcode
                  ${PROJECT_SOURCE_DIR}/../shared/parts/tube_cura.gcode)
set(_dryrun_lines_only ${PROJECT_SOURCE_DIR}/examples/parts/cube20.gcode
                       ${PROJECT_SOURCE_DIR}/../shared/parts/tube_prusa.gcode
                       ${PROJECT_SOURCE_DIR}/../shared/parts/tube_slic3r.gcode)
foreach(part ${_dryrun_parts} ${_dryrun_lines_only})
  get_filename_component(stem ${part} NAME_WE)
  set(mode follower)
  if(part IN_LIST _dryrun_lines_only)
    set(mode lines-only)
  endif()
  add_test(NAME mmcheck_dryrun.${stem}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mmcheck_dryrun.sh $<TARGET_FILE:mmprint> ${MMCHECK}
                   ${CMAKE_CURRENT_SOURCE_DIR}/check_dryrun_lines.py ${part}
                   ${CMAKE_CURRENT_BINARY_DIR}/dryrun_${stem}.csv ${mode})
  set_tests_properties(mmcheck_dryrun.${stem} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# The line-by-line checker can fail: corruptions of a good CSV, each caught by its check.
add_test(NAME check_dryrun_lines.selftest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dryrun_lines_selftest.py
                 $<TARGET_FILE:mmprint> ${CMAKE_CURRENT_SOURCE_DIR}/parts/ring_slic3r_dryrun.gcode
                 ${CMAKE_CURRENT_BINARY_DIR}/selftest)
set_tests_properties(check_dryrun_lines.selftest PROPERTIES
                     ENVIRONMENT "MMPRINT_SHARED=${PROJECT_SOURCE_DIR}/../shared"
                     SKIP_RETURN_CODE 77)

# A print on the simulated robot, judged by the independent checker against the G-code: the true
# nozzle while extruding (odometry only, the default flaws), the part printed where it stands.
# With the cameras in the Release build; odometry alone under the sanitizers, where rendering
# and reading 42 000 frame pairs takes five minutes (the camera code's own suites and
# link_cameras run there too).
set(_truth_options "")
if(MMPRINT_SANITIZE)
  set(_truth_options --no-vision)
endif()
add_test(NAME mmcheck_truth.cube20
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mmcheck_truth.sh $<TARGET_FILE:mmprint> ${MMCHECK}
                 ${PROJECT_SOURCE_DIR}/examples/parts/cube20.gcode
                 ${PROJECT_SOURCE_DIR}/examples/robots/print_here.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/truth_cube20.csv ${_truth_options})
set_tests_properties(mmcheck_truth.cube20 PROPERTIES SKIP_RETURN_CODE 77)
if(NOT MMPRINT_SANITIZE)  # README.md's figure: the print with its cameras (measured 0.163 mm)
  set_tests_properties(mmcheck_truth.cube20 PROPERTIES ENVIRONMENT QUOTED_MM=0.16)
endif()

# The serial stack end to end on a pseudo-terminal: sim --pty-link, print --port, replay, and
# the host killed mid-print (the bridge's watchdog stops the motors).
add_test(NAME link_pty
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_pty.sh $<TARGET_FILE:mmprint>
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/link_moves.yaml ${CMAKE_CURRENT_BINARY_DIR}/link_pty)
set_tests_properties(link_pty PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)  # real time: alone

# Every signal that ends a run, at its worst moment (blocked on a quiet input pipe), in check,
# dry-run and print --sim: each ends within a second, exit 130, no output or temporary file
# left; SIGPIPE does not end it. Then sim (exit 0, link removed, truth log whole), replay with
# the robot moving (exit 130, the robot still), plot mid-drawing (exit 130, no image). Timed:
# alone.
add_test(NAME signals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals.sh $<TARGET_FILE:mmprint>
                              ${CMAKE_CURRENT_BINARY_DIR}/signals
                              ${CMAKE_CURRENT_SOURCE_DIR}/parts/square_here.gcode
                              ${CMAKE_CURRENT_SOURCE_DIR}/parts/here.yaml)
set_tests_properties(signals PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)

# Every number of every configuration key at either end of its range: refused naming a key, or
# lived with by dry-run and print --sim (in time, a documented status, a bounded CSV, and for
# the host's own tuning a print called a success only within 5 mm). About 400 values.
add_test(NAME config_extremes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/config_extremes.py
                 $<TARGET_FILE:mmprint> ${CMAKE_CURRENT_SOURCE_DIR}/parts/square_here.gcode
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/here.yaml ${CMAKE_CURRENT_BINARY_DIR}/config_extremes)
if(MMPRINT_SANITIZE)  # every command some times slower: a minute each is a Release figure;
  # config check and dry-run only (print --sim of every value takes most of an hour there)
  set_tests_properties(config_extremes PROPERTIES TIMEOUT 1200
                       ENVIRONMENT "CONFIG_EXTREMES_TIMEOUT=300;CONFIG_EXTREMES_COMMANDS=dry-run")
else()
  set_tests_properties(config_extremes PROPERTIES TIMEOUT 900)  # measured 163 s
endif()

# Open loop: a dry run of the thesis' experiment replayed in real time to `mmprint sim`, whose
# truth must follow the plan (measured over four runs: the platform's travel −0.3 … +1.8 %,
# rot_q's peak −1.4 … +0.1 %, z_q's peak 0.12 … 0.16 mm off; the bounds, 3 % and 0.5 mm, are
# the issue's). Real time and judged by its accuracy: alone.
add_test(NAME open_loop_replay
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/open_loop_replay.sh $<TARGET_FILE:mmprint>
                 ${PROJECT_SOURCE_DIR}/examples/thesis-trajectory.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/open_loop_replay)
set_tests_properties(open_loop_replay PROPERTIES TIMEOUT 150 RUN_SERIAL TRUE)

# The issue's faults as processes: a relay between `mmprint print --port` and `mmprint sim`.
add_executable(link_relay link_relay.cpp)
target_link_libraries(link_relay PRIVATE mmprint::sim mmprint::core)
mmprint_warnings(link_relay)
add_test(NAME link_faults
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_faults.sh $<TARGET_FILE:mmprint>
                 $<TARGET_FILE:link_relay> ${CMAKE_CURRENT_SOURCE_DIR}/parts/link_moves.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/link_faults)
set_tests_properties(link_faults PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
# A whole part through every fault at once, ten seeds: each print must complete with the
# extruder's count exact (about 16 s of real time a run).
add_test(NAME link_lossy
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_lossy.sh $<TARGET_FILE:mmprint>
                 $<TARGET_FILE:link_relay> ${CMAKE_CURRENT_SOURCE_DIR}/parts/square_here.gcode
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/here.yaml ${CMAKE_CURRENT_BINARY_DIR}/link_lossy)
set_tests_properties(link_lossy PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE
                     ENVIRONMENT "QUOTED_STEPS=316;QUOTED_RUNS=10")  # README.md's figures

# The firmware's own image in the emulated AVR (simavr), against the host's link.
mmprint_test(test_firmware_bridge test_firmware_bridge.cpp)
target_link_libraries(test_firmware_bridge PRIVATE mmprint::avr mmprint::drivers)
target_compile_definitions(test_firmware_bridge PRIVATE
                           MMPRINT_FIRMWARE_ELF="${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf")
add_dependencies(test_firmware_bridge firmware)
add_test(NAME link_firmware
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_firmware.sh $<TARGET_FILE:mmprint>
                 ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/link_moves.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/link_firmware)
set_tests_properties(link_firmware PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
add_test(NAME link_truth
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_truth.sh $<TARGET_FILE:mmprint> ${MMCHECK}
                 ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/square_here.gcode
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/here.yaml ${CMAKE_CURRENT_BINARY_DIR}/link_truth)
# Real time and judged by its accuracy: alone, so that no other test takes its CPU.
set_tests_properties(link_truth PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# README.md's figures. print --port runs in real time in two processes, so its figure moves with
# the machine's load: measured 0.069 … 0.074 mm over 8 runs on an idle machine, 0.073 … 0.082
# with both cores busy, 0.096 once in a fresh clone's CI: quoted as the range 0.07-0.10. The
# firmware's run is --fast, but the emulated AVR runs on its own thread beside the host's, so
# where its cycles fall against the host's periods varies from run to run: 0.067 … 0.092 mm
# over 7 runs here (0.0674 in a fresh clone's CI), quoted as the range 0.07-0.09.
if(NOT MMPRINT_SANITIZE)
  set_tests_properties(link_truth PROPERTIES ENVIRONMENT "QUOTED_PORT_MM=0.07-0.10;QUOTED_FIRMWARE_MM=0.07-0.09")
endif()
# The simulator's cameras as MJPEG streams on 127.0.0.1, read by print --port's capture code.
add_test(NAME link_cameras
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_cameras.sh $<TARGET_FILE:mmprint> ${MMCHECK}
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/square_here.gcode
                 ${CMAKE_CURRENT_SOURCE_DIR}/parts/here.yaml ${CMAKE_CURRENT_BINARY_DIR}/link_cameras)
# Real time, two processes rendering and decoding frames: alone, as link_truth.
set_tests_properties(link_cameras PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(NOT MMPRINT_SANITIZE)  # docs/performance.md's figure
  set_tests_properties(link_cameras PROPERTIES ENVIRONMENT QUOTED_MM=0.08)  # 0.074 … 0.090 measured
endif()
mmprint_test(test_vision test_vision.cpp)
target_link_libraries(test_vision PRIVATE mmprint::vision mmprint::sim_camera opencv_imgproc)
mmprint_test(test_pose_fusion test_pose_fusion.cpp)
target_link_libraries(test_pose_fusion PRIVATE mmprint::control)
mmprint_test(test_faults test_faults.cpp)  # sim.faults: the plant's and the print's
target_link_libraries(test_faults PRIVATE mmprint::sim_camera)
mmprint_test(test_camera SERIAL test_camera.cpp)  # the streams' frames against the clock
target_link_libraries(test_camera PRIVATE mmprint::camera mmprint::sim_camera)
if(MMPRINT_SANITIZE)  # without the vptr check, as the server it starves of descriptors
  set_source_files_properties(test_camera.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
mmprint_test(test_calibration SERIAL test_calibration.cpp)  # live views held for seconds
target_link_libraries(test_calibration PRIVATE mmprint::vision mmprint::sim_camera opencv_imgcodecs
                                               opencv_videoio opencv_imgproc)
target_compile_definitions(test_calibration PRIVATE MMPRINT_BINARY="$<TARGET_FILE:mmprint>")
add_dependencies(test_calibration mmprint)
