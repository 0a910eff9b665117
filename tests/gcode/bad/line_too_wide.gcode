; expect: 5:12: extrudes a line of 1.804 mm² (3.000 mm of 1.75-mm filament over 4.000 mm): more than print_head.max_extrude_cross_section (1.000 mm²)
; sliced for a 0.8-mm nozzle and 0.6-mm layers, or E read as relative when it was absolute
M83
G1 X10 Y10 F1200
G1 X14 Y10 E3
