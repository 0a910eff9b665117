# The simulated hardware: the MD25 boards and EMG30 motors (issue 5), later the whole robot.
mmprint_library(sim
  src/emg30.cpp
  src/md25.cpp
  src/robot.cpp
  src/sim_device.cpp
  PUBLIC mmprint::core mmprint::drivers Eigen3::Eigen)
