# The bridge firmware's image in an emulated AVR (simavr), as the simulator's bridge: Debian's
# libsimavr-dev (with libelf-dev). Required: `sim --firmware`, `print --sim --firmware` and the
# firmware's tests depend on it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
if(NOT SIMAVR_FOUND)
  message(FATAL_ERROR "simavr not found: install Debian's libsimavr-dev and libelf-dev "
                      "(scripts/setup.sh installs every package mmprint needs)")
endif()
mmprint_library(avr
  src/firmware_bridge.cpp
  PUBLIC mmprint::sim
  PRIVATE mmprint::protocol fmt::fmt PkgConfig::SIMAVR)
