; expect: 3:7: unexpected character '@'
G1 X1
G1 X2 @
