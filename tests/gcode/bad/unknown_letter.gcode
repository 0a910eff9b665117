; expect: 3:10: G1 does not take a parameter Q
G1 X1
G1 X2 Y2 Q4
