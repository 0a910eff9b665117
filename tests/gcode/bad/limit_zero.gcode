; expect: 3:6: M203 X0 would stop the machine: the value must be positive
G1 X1
M203 X0
