; expect: 3:7: Y is NaN or Inf: G-code numbers must be finite
G1 X1
G1 X2 Y -inf
