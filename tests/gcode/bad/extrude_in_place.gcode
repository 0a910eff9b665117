; expect: 4:4: pushes 100.000 mm of filament without moving X or Y: more than print_head.max_extrude_only_distance (50 mm)
; a filament load written as one extrusion
M83
G1 E100 F300
