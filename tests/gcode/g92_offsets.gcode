; G92 shifts on every axis, undone in the machine frame; G28 homes and clears them
G1 X10 Y10 Z5 F6000
G92 X0 Y0
G1 X5 Y5
G92 Z0
G1 Z1
G28 X
G1 X1
G92 E10
M82
G1 X60 E11
G28
G1 X1 Y1 Z1
G92
G1 X2
