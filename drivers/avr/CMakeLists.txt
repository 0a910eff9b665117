# The bridge firmware's image in an emulated AVR (simavr), as the simulator's bridge.
# Debian: libsimavr-dev (with libelf-dev); without it mmprint builds without --firmware.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
if(NOT SIMAVR_FOUND)
  message(STATUS "simavr not found (Debian: libsimavr-dev): no --firmware in mmprint sim/print")
  set(MMPRINT_HAVE_SIMAVR OFF PARENT_SCOPE)
  return()
endif()
set(MMPRINT_HAVE_SIMAVR ON PARENT_SCOPE)
mmprint_library(avr
  src/firmware_bridge.cpp
  PUBLIC mmprint::sim
  PRIVATE mmprint::protocol fmt::fmt PkgConfig::SIMAVR)
