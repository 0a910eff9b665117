; expect: 3:1: the end point is 1.0000 mm off the circle (radius 10.0000 mm at the start, 11.0000 mm at the end; tolerance 0.01 mm)
G1 X10 Y0
G3 X0 Y11 I-10 J0
