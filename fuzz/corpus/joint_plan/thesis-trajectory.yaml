# The experiment of the thesis, section 3.2: each joint moved on its own, every piece a cubic
# time law (zero speed at both ends), 65 s in all.
#
#   mmprint dry-run examples/thesis-trajectory.yaml -o thesis.csv
#   mmprint plot thesis.csv -o thesis.png
#
# The thesis does not say how long the prismatic joints take to return; 5 s makes its total of
# 65 s (5 + 10 + 10 + 10 + 10 + 10 + 5 + 5). Nor does it give the arm's start: the posture
# below is the configuration's preferred one, the nozzle 5 cm up.
trajectory: joint-space
start: {rot_q: 0.0, z_q: 0.05, r_q: 0.175}
pieces:
  - {hold: 5}                              # still, for the pose filters to settle
  - {duration: 10, forward: 0.10}          # the platform 10 cm straight ahead
  - {duration: 10, rot_q: 0.25}            # the revolute joint out…
  - {duration: 10, rot_q: -0.25}           # …and back
  - {duration: 10, turn: 0.1745}           # the platform turns 10° ("0.0.1745 rad": ERRATA)
  - {duration: 10, z_q: 0.02, r_q: 0.02}   # both prismatic joints advance 2 cm together…
  - {duration: 5, z_q: -0.02, r_q: -0.02}  # …and return
  - {hold: 5}                              # hold the final position
