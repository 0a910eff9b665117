; expect: 3:1: G10 with P/L/R sets tool offsets or temperatures (LinuxCNC, RepRapFirmware): not supported; Marlin's G10 [S1] retracts
G1 X1
G10 L2 P1 X0
