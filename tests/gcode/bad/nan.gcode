; expect: 3:4: X is NaN or Inf: G-code numbers must be finite
G1 X1
G1 Xnan Y2
