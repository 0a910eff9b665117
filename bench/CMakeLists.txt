find_package(benchmark REQUIRED)

add_library(mmprint_bench_support STATIC gcode_generator.cpp)
target_link_libraries(mmprint_bench_support PUBLIC fmt::fmt)
target_include_directories(mmprint_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_gcode bench_gcode.cpp)
target_link_libraries(bench_gcode PRIVATE mmprint_bench_support mmprint::gcode benchmark::benchmark)

add_executable(gen_gcode gen_gcode.cpp)
target_link_libraries(gen_gcode PRIVATE mmprint_bench_support fmt::fmt)

add_executable(peak_rss peak_rss.cpp)

# Kinematics against orocos KDL (a benchmark-only dependency: liborocos-kdl-dev).
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(bench_kinematics bench_kinematics.cpp)
  target_include_directories(bench_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_kinematics PRIVATE mmprint::kinematics benchmark::benchmark
                                                 ${orocos_kdl_LIBRARIES})
else()
  message(WARNING "orocos KDL not found: bench_kinematics is not built (apt-get install liborocos-kdl-dev)")
endif()

add_executable(read_gcode read_gcode.cpp)
target_link_libraries(read_gcode PRIVATE mmprint::gcode fmt::fmt)

# The dry run end to end on the 200 000-move part.
add_executable(bench_dryrun bench_dryrun.cpp)
target_link_libraries(bench_dryrun PRIVATE mmprint_bench_support mmprint::host benchmark::benchmark)

# The closed loop's figures on the simulated robot (not a timing benchmark: it prints errors).
add_executable(sim_figures sim_figures.cpp)
target_link_libraries(sim_figures PRIVATE mmprint::host fmt::fmt)
target_compile_definitions(sim_figures PRIVATE MMPRINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The bridge link's budget over a pseudo-terminal: bytes per cycle, utilisation, round trips.
add_executable(link_budget link_budget.cpp)
target_link_libraries(link_budget PRIVATE mmprint::host mmprint::sim mmprint::drivers fmt::fmt)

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
