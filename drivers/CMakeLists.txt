# The host's side of the robot's hardware: the device seam, the bridge link over the serial
# port (Boost.Asio, header-only in Debian's libboost-dev; one I/O thread), and — in camera/,
# its own library because OpenCV's videoio comes with it — the cameras' capture.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
mmprint_library(drivers
  src/bridge_link.cpp
  src/device.cpp
  src/md25_interface.cpp
  src/serial_link.cpp
  PUBLIC mmprint::protocol mmprint::core Threads::Threads
  PRIVATE fmt::fmt Boost::headers)
add_subdirectory(camera)
