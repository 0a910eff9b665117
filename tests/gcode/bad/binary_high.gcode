; expect: 3:7: unexpected non-ASCII byte 0xFF outside a comment
G1 X1
G1 X2 ÿþ
