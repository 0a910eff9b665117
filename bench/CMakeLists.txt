find_package(benchmark REQUIRED)

add_library(mmprint_bench_support STATIC gcode_generator.cpp)
target_link_libraries(mmprint_bench_support PUBLIC fmt::fmt)
target_include_directories(mmprint_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_gcode bench_gcode.cpp)
target_link_libraries(bench_gcode PRIVATE mmprint_bench_support mmprint::gcode benchmark::benchmark)

add_executable(gen_gcode gen_gcode.cpp)
target_link_libraries(gen_gcode PRIVATE mmprint_bench_support fmt::fmt)

add_executable(peak_rss peak_rss.cpp)
