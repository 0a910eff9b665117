; expect: 3:4: X 1000000 mm is absurd: beyond the 100 m of gcode.max_coordinate
G1 X1
G1 X1000000 Y1
