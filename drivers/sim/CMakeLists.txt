# The simulated hardware: the MD25 boards and EMG30 motors (issue 5), later the whole robot.
mmprint_library(sim
  src/emg30.cpp
  src/md25.cpp
  PUBLIC mmprint::core)
