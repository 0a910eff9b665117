find_package(benchmark REQUIRED)

add_library(mmprint_bench_support STATIC gcode_generator.cpp host_reference.cpp)
target_link_libraries(mmprint_bench_support PUBLIC fmt::fmt benchmark::benchmark)
target_include_directories(mmprint_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_gcode bench_gcode.cpp)
target_link_libraries(bench_gcode PRIVATE mmprint_bench_support mmprint::gcode benchmark::benchmark)

add_executable(gen_gcode gen_gcode.cpp)
target_link_libraries(gen_gcode PRIVATE mmprint_bench_support fmt::fmt)

add_executable(peak_rss peak_rss.cpp)

# Kinematics against orocos KDL (liborocos-kdl-dev; tests/test_kinematics_kdl checks the
# figures agree).
find_package(orocos_kdl REQUIRED)
add_executable(bench_kinematics bench_kinematics.cpp)
target_include_directories(bench_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(bench_kinematics PRIVATE mmprint::kinematics benchmark::benchmark
                                               ${orocos_kdl_LIBRARIES})

add_executable(read_gcode read_gcode.cpp)
target_link_libraries(read_gcode PRIVATE mmprint::gcode fmt::fmt)

# The dry run end to end on the 200 000-move part.
add_executable(bench_dryrun bench_dryrun.cpp)
target_link_libraries(bench_dryrun PRIVATE mmprint_bench_support mmprint::host benchmark::benchmark)

# The closed loop's figures on the simulated robot (not a timing benchmark: it prints errors).
add_executable(sim_figures sim_figures.cpp)
target_link_libraries(sim_figures PRIVATE mmprint::runtime mmprint::sim_camera fmt::fmt)
target_compile_definitions(sim_figures PRIVATE MMPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The bridge link's budget over a pseudo-terminal: bytes per cycle, utilisation, round trips.
add_executable(link_budget link_budget.cpp)
target_link_libraries(link_budget PRIVATE mmprint::runtime mmprint::avr fmt::fmt)

# The cameras' figures on the simulated robot (issue 7): with and without vision, the thesis'
# scheme on the same frames.
add_executable(vision_figures vision_figures.cpp)
target_link_libraries(vision_figures PRIVATE mmprint::host mmprint::sim_camera opencv_imgcodecs
                                             fmt::fmt)
target_compile_definitions(vision_figures PRIVATE MMPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Chessboard views of the simulated cameras, to try calibrate-cameras on.
add_executable(chessboard_views chessboard_views.cpp)
target_link_libraries(chessboard_views PRIVATE mmprint::sim_camera opencv_imgcodecs fmt::fmt)
mmprint_warnings(chessboard_views)

# The vision pipeline per stereo pair (issue 7: ≤ 5 ms at 640×480 on one core).
add_executable(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE mmprint::vision mmprint::sim_camera opencv_imgcodecs
                                           benchmark::benchmark)

# print --sim --fast with the cameras and with odometry alone, the binary as a user runs it
# (issue 19 point 8).
add_executable(bench_print bench_print.cpp)
target_link_libraries(bench_print PRIVATE benchmark::benchmark fmt::fmt)
target_compile_definitions(bench_print PRIVATE MMPRINT_BINARY="$<TARGET_FILE:mmprint>"
                                               MMPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_print mmprint mmprint-vision)

# The figures of README.md and docs/performance.md that these programs produce, checked by
# ctest (label `figures`): each exits 1 when a figure misses its target. Real time or judged
# by its accuracy: alone.
if(MMPRINT_BUILD_TESTS)
  add_test(NAME figures.sim COMMAND sim_figures)
  add_test(NAME figures.vision COMMAND vision_figures)
  add_test(NAME figures.link COMMAND link_budget)
  add_test(NAME figures.link_firmware
           COMMAND link_budget 5 --firmware ${MMPRINT_FIRMWARE_DIR}/bridge_atmega328p.elf)
  # The benchmarks' design targets (docs/performance.md: far enough from what was measured
  # that a slower machine meets them too; the figures themselves are the benchmark runs').
  set(_check /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_targets.py)
  # The reader's speed in lines per host reference job, the job timed between the reader's
  # iterations (host_reference.hpp): lines/s alone measured the machine's phase (3.0 … 5.5 M
  # lines/s over twelve runs on 2026-12-21, 2.9 M in one CI run; 9.8 M in docs/performance.md's
  # fast phase), lines/reference 60 … 72 k over eighteen such runs, 56 k in a full run at the
  # reference's slowest (20.9 ns a call).
  add_test(NAME figures.bench_gcode
           COMMAND ${_check} $<TARGET_FILE:bench_gcode> "BM_ReaderFromFile:lines/reference>=4.5e4")
  add_test(NAME figures.bench_kinematics
           COMMAND ${_check} $<TARGET_FILE:bench_kinematics> "BM_IkStep:time<=500"
                   "BM_IkStep:faster_than:BM_IkStep_KdlWdls>=5")
  add_test(NAME figures.bench_vision
           COMMAND ${_check} $<TARGET_FILE:bench_vision> "BM_LocatePair:time<=5e6")
  # The dry run's speed against the host's own in the same run (docs/performance.md): the
  # machine's speed comes and goes by half, so lines/s alone measured the phase, not the code.
  # The target, 500 k lines/s at the reference's 10.8 ns a call, is 200 000 lines in at most
  # 1/0.027 of the reference job's time (measured 0.0326 … 0.0462 on 2026-12-21).
  add_test(NAME figures.bench_dryrun
           COMMAND ${_check} $<TARGET_FILE:bench_dryrun>
                   "BM_DryRun200kMoves:faster_than:BM_HostReference>=0.027")
  # print --sim --fast of the cube with the cameras against odometry alone in the same run
  # (issue 19 point 8, docs/performance.md): the real-time factor itself measured the
  # machine's phase (69–147× on 2026-12-21, the odometry alone 590–780× beside it), the ratio
  # the code, though less: the cameras' run on two cores, and the second comes and goes too.
  # The ratio, odometry's time over the cameras', measured 0.115–0.16 (6.3–8.7 times as long).
  add_test(NAME figures.bench_print
           COMMAND ${_check} $<TARGET_FILE:bench_print>
                   "BM_PrintCubeCameras:faster_than:BM_PrintCubeOdometry>=0.105")
  set_tests_properties(figures.sim figures.vision figures.link figures.link_firmware
                       figures.bench_gcode figures.bench_kinematics figures.bench_vision
                       figures.bench_dryrun figures.bench_print
                       PROPERTIES LABELS figures RUN_SERIAL TRUE TIMEOUT 300)
endif()
