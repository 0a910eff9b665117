; expect: 3:9: bad checksum: '*' must be followed by a number 0..255 at the end of the line
G1 X1
N2 G1 X2*x1
