# A long part on the default robot, with the cameras (the default map): the platform drives the
# length of the part while the arm prints. The leash is 6 cm, not the default 3: the travel from
# the G-code's home to the part's start then leaves the platform's heading alone (with 3 cm it
# turns the platform 70° towards the start, and the first line is printed while it turns back —
# 0.93 mm RMS on the path instead of 0.44).
#   build/bench/vision_figures examples/parts/rail600.gcode --config examples/robots/rail.yaml
control:
  ik:
    leash: 0.06                 # [m] nozzle excursion the arm takes before the platform follows
