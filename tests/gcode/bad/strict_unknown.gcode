; expect: 3:1: unknown command M999: ignored (an error with --strict)
G1 X1
M999
