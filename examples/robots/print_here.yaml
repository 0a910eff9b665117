# Print a small part where the robot stands with the arm alone: the part lands where the
# default placement puts it (the G-code's bed centre, 100, 100 mm, under the nozzle's start),
# and the platform leaves the arm 12 cm of reach before it follows — a 20-mm part and the moves
# to and from its home stay within it, so the platform, the less precise actuator, barely
# moves and odometry alone keeps the part true. (12 cm is too much for a part wider than the
# arm's stroke: keep the default 3 cm for those.)
#   build/mmprint print examples/parts/cube20.gcode --sim --config examples/robots/print_here.yaml
control:
  ik:
    leash: 0.12                 # [m] nozzle excursion the arm takes before the platform follows
