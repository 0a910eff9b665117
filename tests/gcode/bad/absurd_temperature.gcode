; expect: 3:6: 950 °C is above this machine's hotend limit of 300 °C (gcode.max_hotend_temperature)
G1 X1
M104 S950
