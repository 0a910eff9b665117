; expect: 3:7: '(' comment is not closed on this line
G1 X1
G1 X2 (comment Y1
