; expect: 3:6: carriage return inside a line (old Mac line endings?)
G1 X1
G1 X2G1 X3G1 X4
