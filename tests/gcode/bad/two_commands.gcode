; expect: 3:8: G92 and G1 on one line would share their parameters: put them on separate lines
G1 X1
G92 X0 G1 Y2
