; expect: 3:6: S needs a number, not a string
G1 X1
M104 S"hot"
