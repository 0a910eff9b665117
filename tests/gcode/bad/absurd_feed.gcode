; expect: 3:7: F 1000000 mm/min is absurd (more than 10 m/s)
G1 X1
G1 X2 F1000000
