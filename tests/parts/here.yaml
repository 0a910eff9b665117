# The G-code's origin under the nozzle's start (the built-in default puts a 200-mm bed's
# centre there): tests/parts/square_here.gcode prints where the robot stands.
part:
  origin: [0.0, -0.275, 0.0]
