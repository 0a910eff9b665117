# The host's side of the robot: the device seam (issue 5), the wire protocol (protocol/) and,
# with issue 6, the serial link.
# Boost.Asio (header-only, Debian's libboost-dev) for the serial port; a thread for its I/O.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
mmprint_library(drivers
  src/bridge_link.cpp
  src/device.cpp
  src/serial_link.cpp
  PUBLIC mmprint::protocol mmprint::core Threads::Threads
  PRIVATE fmt::fmt Boost::headers)
add_subdirectory(protocol)
add_subdirectory(sim)
add_subdirectory(avr)
set(MMPRINT_HAVE_SIMAVR ${MMPRINT_HAVE_SIMAVR} PARENT_SCOPE)
add_subdirectory(sim_camera)
add_subdirectory(camera)
