cmake_minimum_required(VERSION 3.22)
project(mmprint VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MMPRINT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MMPRINT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MMPRINT_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(MMPRINT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

include(cmake/MmprintTargets.cmake)

# Nothing here reads errno after a math call: without it, sqrt and friends compile to single
# instructions instead of a call guarded for the error case (IEEE semantics are unchanged).
add_compile_options(-fno-math-errno)

if(MMPRINT_BUILD_FUZZ)
  # Coverage instrumentation and sanitizers for every library the fuzz targets link.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MMPRINT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Each library's sections of the configuration (header-only), then the libraries.
foreach(_lib kinematics drivers control sim vision gcode planner runtime)
  add_subdirectory(${_lib}/config)
endforeach()
add_subdirectory(core)
add_subdirectory(gcode)
add_subdirectory(kinematics)
add_subdirectory(planner)
add_subdirectory(protocol)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(firmware)
add_subdirectory(vision)
add_subdirectory(control)
add_subdirectory(runtime)
add_subdirectory(plot)
add_subdirectory(host)

if(MMPRINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MMPRINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MMPRINT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
