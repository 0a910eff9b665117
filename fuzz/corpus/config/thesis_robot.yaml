# An example robot configuration: the built-in defaults of the thesis robot, with the part
# placed 30 cm ahead of the platform's start. Any key left out keeps its default; run
# `mmprint config show --config examples/robots/thesis_robot.yaml` for the effective values
# with their units and sources, and `mmprint config check FILE` after editing.
geometry:
  hplat: 0.15          # [m] arm base above the wheel-axis frame
  dbase: 0.10          # [m] wheel-axis centre to arm base
  alpha: 0.0           # [rad]
  ee: 0.15             # [m] nozzle below the last frame
platform:
  wheel_radius: 0.05   # [m]
  track_width: 0.25    # [m]
  initial_pose: [0.0, 0.0, 0.0]   # [m, m, rad]
limits:
  rot_q: [-1.5707963267948966, 1.5707963267948966]   # [rad]
  z_q: [0.0, 0.15]     # [m]
  r_q: [0.05, 0.30]    # [m]
control:
  rate_hz: 100.0       # [Hz]
part:
  origin: [0.3, -0.275, 0.0]   # [m] the G-code origin in the world
  yaw: 0.0                     # [rad]
