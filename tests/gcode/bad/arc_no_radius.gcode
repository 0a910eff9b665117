; expect: 3:10: I and J are both zero: the arc has no radius
G1 X1 Y1
G2 X2 Y2 I0 J0
