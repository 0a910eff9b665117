; expect: 4:1: the file opens with '%' but ends without the closing '%': it looks truncated
%
G1 X1
G1 X2
