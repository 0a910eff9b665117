# libFuzzer targets; configure with clang and -DMMPRINT_BUILD_FUZZ=ON (scripts/test.sh does).
foreach(target fuzz_gcode fuzz_config)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mmprint::gcode mmprint::core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# The joint-space trajectory files (host/joint_plan).
add_executable(fuzz_joint_plan fuzz_joint_plan.cpp)
target_link_libraries(fuzz_joint_plan PRIVATE mmprint::host mmprint::planner mmprint::core)
target_link_options(fuzz_joint_plan PRIVATE -fsanitize=fuzzer)

# `mmprint plot` on arbitrary CSV (plot/).
add_executable(fuzz_plot fuzz_plot.cpp)
target_link_libraries(fuzz_plot PRIVATE mmprint::plot mmprint::core)
target_link_options(fuzz_plot PRIVATE -fsanitize=fuzzer)

# The wire protocol's frame and message decoders (protocol).
add_executable(fuzz_frame fuzz_frame.cpp)
target_link_libraries(fuzz_frame PRIVATE mmprint::protocol)
target_link_options(fuzz_frame PRIVATE -fsanitize=fuzzer)
