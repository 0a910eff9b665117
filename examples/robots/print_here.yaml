# Print where the robot stands: the G-code's bed centre (100, 100 mm, a 200-mm bed) lands under
# the nozzle's starting point, and the platform leaves the arm 12 cm of reach before it
# follows — the arm alone covers a 20-mm part and the moves to and from its home, so the
# platform, the less precise actuator, barely moves and odometry alone keeps the part true.
#   build/mmprint print examples/parts/cube20.gcode --sim --config examples/robots/print_here.yaml
part:
  origin: [-0.1, -0.375, 0.0]   # [m] nozzle start (0, -0.275) minus the bed centre
control:
  ik:
    leash: 0.12                 # [m] nozzle excursion the arm takes before the platform follows
