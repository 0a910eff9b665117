; G20 inches apply to X Y Z E and F; G21 back to millimetres
G20
M83
G1 X1 Y0.5 Z0.01 F10
G1 X2 E0.1
G21
G1 X60 Y10 F600
