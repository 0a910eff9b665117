; expect: 3:4: X needs a number, found '#'
G1 X1
G1 X#1
