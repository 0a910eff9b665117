; expect: 3:4: bad number for X: '1.2.3'
G1 X1
G1 X1.2.3
