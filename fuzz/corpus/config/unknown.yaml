gcode:
  arc_tolerence: 1
