pieces:
  - {hold: 1}
  - {duration: 2, forward: 0.01, turn: 0.1}
