# Six seconds of every joint moving, for the link tests (tests/link_pty.sh): short enough to
# print three times, long enough to kill the host in the middle.
trajectory: joint-space
start: {rot_q: 0.0, z_q: 0.05, r_q: 0.175}
pieces:
  - {hold: 0.5}
  - {duration: 2, forward: 0.02, rot_q: 0.1}
  - {duration: 1.5, z_q: 0.005, r_q: 0.01}
  - {duration: 1.5, turn: 0.05, rot_q: -0.1}
  - {hold: 0.5}
