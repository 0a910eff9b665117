part:
  origin: [1, 2, 3]
  yaw: 0.5
