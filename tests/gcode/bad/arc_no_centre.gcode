; expect: 3:1: G3 needs I/J (centre) or R (radius)
G1 X1 Y1
G3 X2 Y2
