; expect: 3:11: R 3 mm is shorter than half the chord (5 mm): no circle joins the two points
G1 X0 Y0
G2 X10 Y0 R3
