; expect: 3:4: G4 dwell of 172800 s is absurd (more than a day)
G1 X1
G4 S172800
