; expect: 3:10: Y needs a number
G1 X1
G1 X2 E1 Y
