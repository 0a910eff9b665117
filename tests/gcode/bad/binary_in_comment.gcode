; expect: 3:8: binary byte 0x1B in a comment
G1 X1
; junk [0m
