; what the machine does not do exactly as written: each is a warning with its place
G1 X5 Y5 F600
G1 F0
M999 S1
X7 Y7
G1 X0 Y{machine_depth}
M600
