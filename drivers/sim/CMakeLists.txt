# The simulated hardware (issue 5): the EMG30 motors, the MD25 boards, the whole robot and the
# device seam in front of it.
mmprint_library(sim
  src/bridge_sim.cpp
  src/emg30.cpp
  src/md25.cpp
  src/robot.cpp
  src/sim_device.cpp
  src/simulated_bridge.cpp
  PUBLIC mmprint::core mmprint::kinematics mmprint::drivers mmprint::protocol Eigen3::Eigen
  PRIVATE fmt::fmt)
