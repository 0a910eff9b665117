# The host's side of the robot: the device seam (issue 5), the wire protocol (protocol/) and,
# with issue 6, the serial link.
mmprint_library(drivers
  src/bridge_link.cpp
  src/device.cpp
  PUBLIC mmprint::protocol
  PRIVATE fmt::fmt)
add_subdirectory(protocol)
add_subdirectory(sim)
