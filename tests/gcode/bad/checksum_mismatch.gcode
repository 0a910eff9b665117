; expect: 3:17: checksum mismatch: the line says *99, its bytes give *101
N1 G1 X1*96
N2 G1 X2 Y2 E0.5*99
