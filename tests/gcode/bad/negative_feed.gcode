; expect: 3:7: F -5 is negative: a feed rate must be positive
G1 X1
G1 X2 F-5
