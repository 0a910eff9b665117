; a full circle (start = end) and a helix with one extra turn (P1)
G21
G90
M83
G1 X3 Y0 Z0.2 F900
G3 X3 Y0 I-3 J0 E1
G2 X3 Y0 Z1.2 I-3 J0 P1 E2
