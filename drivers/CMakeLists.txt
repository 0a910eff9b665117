# The host's side of the robot: the device seam (issue 5); the wire protocol and the serial
# link come with issue 6.
mmprint_library(drivers src/device.cpp)
add_subdirectory(sim)
