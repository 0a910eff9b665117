; A 10-mm square, three layers, at the machine origin — placed under the nozzle's start by
; tests/parts/here.yaml, so that it prints at once: a short extruding part for the link's
; end-to-end tests (the print head's steps in the simulator's truth against the G-code).
G21 ; millimetres
G90 ; absolute coordinates
M82 ; absolute E
G92 E0
G1 Z0.2 F600
G1 X0 Y0 F1200
G1 X10 Y0 E0.35
G1 X10 Y10 E0.70
G1 X0 Y10 E1.05
G1 X0 Y0 E1.40
G1 E0.60 F2100 ; retract
G1 Z0.4 F600
G1 E1.40 F2100 ; unretract
G1 X10 Y0 E1.75 F1200
G1 X10 Y10 E2.10
G1 X0 Y10 E2.45
G1 X0 Y0 E2.80
G1 Z0.6 F600
G1 X10 Y0 E3.15 F1200
G1 X10 Y10 E3.50
G1 X0 Y10 E3.85
G1 X0 Y0 E4.20
G1 E3.40 F2100 ; retract
G1 Z5 F600
