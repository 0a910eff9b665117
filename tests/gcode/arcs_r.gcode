; R form: R > 0 the short arc, R < 0 the long one
G21
G90
G1 X0 Y0 F1200
G2 X4 Y0 R2
G3 X0 Y0 R-2.5
