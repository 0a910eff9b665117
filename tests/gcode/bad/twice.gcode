; expect: 3:10: Y is given twice on one line
G1 X1
G1 X2 Y1 Y2
