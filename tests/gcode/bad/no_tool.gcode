; expect: 3:1: tool T1 does not exist: this machine has 1 extruder (gcode.extruders)
G1 X1
T1
