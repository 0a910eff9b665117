; expect: 3:7: the file ends in the middle of a line (truncated?): Y needs a number
G1 X1
G1 X2 Y