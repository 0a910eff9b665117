# The plant: the simulated robot's hardware — the EMG30 motors, the MD25 boards, the drives, the
# platform on its floor — and the simulated bridges in front of it. camera/ renders its cameras
# (OpenCV) and avr/ runs the firmware's image (simavr): each its own library, linked only where
# needed.
mmprint_library(sim
  src/bridge_sim.cpp
  src/emg30.cpp
  src/faults.cpp
  src/md25.cpp
  src/robot.cpp
  src/sim_device.cpp
  src/simulated_bridge.cpp
  src/true_geometry.cpp
  PUBLIC mmprint::core mmprint::drivers mmprint::protocol Eigen3::Eigen
  PRIVATE fmt::fmt)
add_subdirectory(camera)
add_subdirectory(avr)
