%
; N and checksums, % delimiters, tabs, CRLF, ( ) comments, words without spaces
N10 G21*43
N11 G90 G1 X1 Y1 F600*39
N12 g1 x2 y2 e.5*100 ; lower case, comment after the checksum
N13 G1	X3	Y3*27
N14 G1 (inline comment) X4 Y4*103
G1X5Y5E.25Z+.3
G1 X-.5 Y5.

	
%
G1 X100 ; after the closing %: not executed
