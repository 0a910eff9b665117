# The host's side of the robot: the device seam (issue 5), the wire protocol (protocol/) and,
# with issue 6, the serial link.
mmprint_library(drivers src/device.cpp)
add_subdirectory(protocol)
add_subdirectory(sim)
