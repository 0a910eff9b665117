; expect: 3:6: M106 S300: S must be from 0 to 255
G1 X1
M106 S300
