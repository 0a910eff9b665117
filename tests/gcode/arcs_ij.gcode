; quarter arcs with I/J, both directions, with extrusion
G21
G90
M83
G1 X2 Y0 F600
G3 X0 Y2 I-2 J0 E0.3
G2 X-2 Y4 I0 J2 E0.3
G91
G3 X2 Y2 I2 J0
G90
