# mmprint effective configuration (SI units: m, s, rad, degC).
# Every key may be given in a --config file; absent keys keep these values.
geometry:
  hplat: 0.15                            # [m] height of the arm's base above the wheel-axis frame (Table 1 row 5); assumed: the thesis gives no figure, chosen so that the nozzle reaches the floor at z_q = 0
  dbase: 0.1                             # [m] wheel-axis centre to arm base (Table 1 row 7); assumed: no figure in the thesis, the base at the platform's side
  alpha: 0.0                             # [rad] angle of the base offset (Table 1 rows 6, 8); assumed: 0, the base beside the wheel axis
  ee: 0.15                               # [m] nozzle offset along the last frame's z, which points down (Table 1 row 12; ERRATA: it lowers the nozzle); assumed equal to hplat
platform:
  wheel_radius: 0.05                     # [m] wheel radius; datasheet: the 100 mm wheels of the EMG30/MD25 drive kit
  track_width: 0.25                      # [m] distance between the wheels' contact lines; assumed for the Rasteirinho platform
  initial_pose: [0.0, 0.0, 0.0]          # [m, m, rad] x_q, y_q, theta_q of the wheel-axis centre at the start (world frame)
limits:
  rot_q: [-1.5707963267948966, 1.5707963267948966] # [rad] stroke of the revolute joint; assumed: a half turn, the arm on the platform's side
  z_q: [0.0, 0.15]                       # [m] stroke of the vertical leadscrew; assumed: 15 cm of build height
  r_q: [0.05, 0.3]                       # [m] stroke of the horizontal leadscrew; assumed: 5 to 30 cm from the revolute axis (r_q = 0 is a singularity)
  velocity:
    v: 0.3                               # [m/s] platform speed; assumed: a third of the EMG30's rated 0.89 m/s on these wheels
    omega: 1.5                           # [rad/s] platform turn rate; assumed
    rot_dot: 0.55                        # [rad/s] revolute joint; from the EMG30's rated 170 rpm through the worm gear
    z_dot: 0.02                          # [m/s] vertical leadscrew; from 170 rpm and the lead
    r_dot: 0.02                          # [m/s] horizontal leadscrew; from 170 rpm and the lead
  acceleration:
    v: 0.5                               # [m/s^2] platform; assumed: no wheel slip on a smooth floor
    omega: 3.0                           # [rad/s^2] platform; assumed
    rot_dot: 1.5                         # [rad/s^2] revolute joint; assumed
    z_dot: 0.1                           # [m/s^2] vertical leadscrew; assumed
    r_dot: 0.1                           # [m/s^2] horizontal leadscrew; assumed
drive:
  worm_ratio: 30.0                       # [1] motor turns per turn of the revolute joint (thesis: a worm-and-wheel set); assumed 30:1
  lead_z: 0.008                          # [m/rev] travel per turn of the vertical leadscrew; assumed: a T8 screw of 8 mm lead
  lead_r: 0.008                          # [m/rev] travel per turn of the horizontal leadscrew; assumed: as lead_z
motor:
  voltage: 12.0                          # [V] EMG30 rated voltage (datasheet)
  rated_speed: 17.802358                 # [rad/s] EMG30 rated output speed, 170 rpm (datasheet)
  no_load_speed: 22.619467               # [rad/s] EMG30 no-load output speed, 216 rpm (datasheet)
  rated_torque: 0.1471                   # [N*m] EMG30 rated torque, 1.5 kg*cm (datasheet)
  stall_current: 2.5                     # [A] EMG30 stall current (datasheet)
  encoder_counts: 360.0                  # [1/rev] EMG30 encoder counts per output revolution (datasheet)
dynamics:
  rot_mass: 0.6                          # [kg] what the revolute joint turns besides the carriages; assumed
  rot_inertia: 0.002                     # [kg*m^2] of the column about the revolute axis; assumed
  z_mass: 0.45                           # [kg] vertical carriage; assumed
  r_mass: 0.3                            # [kg] horizontal arm with the print head; assumed
  r_inertia: 0.001                       # [kg*m^2] of the horizontal arm about its centre of mass (vertical axis); assumed
  r_com: 0.0                             # [m] the horizontal arm's centre of mass, from the nozzle axis towards the column; assumed
control:
  rate_hz: 100.0                         # [Hz] control and trajectory sampling rate (the thesis ran the loop at 100 Hz)
  ik:
    yaw_task: 0                          # [1] 0: the nozzle's position is the task (its yaw is free: a round nozzle), 1: position and yaw
    kp_period: 0.5                       # [1] K_P*T of the closed-loop IK (eq. 12): the error shrinks by (1 - K_P*T) per period
    sigma_threshold: 0.02                # [1] damping starts when the smallest singular value falls below this (Chiaverini 1994)
    damping_max: 0.02                    # [1] largest damping factor, reached at the singularity
    weight_v: 400.0                      # [1] cost of platform speed against the arm joints' (the platform is the less precise actuator)
    weight_omega: 400.0                  # [1] cost of platform turning
    posture_gain: 0.5                    # [1/s] null-space pull towards the preferred arm posture
    rot_preferred: 0.0                   # [rad] preferred revolute angle (inside limits.rot_q)
    r_preferred: 0.175                   # [m] preferred horizontal reach (inside limits.r_q)
    leash: 0.03                          # [m] how far the nozzle may go before it drags the platform (smaller features are printed by the arm alone)
    guide_omega: 1.5                     # [rad/s] natural frequency of the platform's reference (critically damped)
    heading_omega: 1.0                   # [rad/s] natural frequency of the reference heading
    max_turn_rate: 0.3                   # [rad/s] fastest turn of the reference heading
    max_turn_accel: 0.5                  # [rad/s^2] largest angular acceleration of the reference heading
part:
  origin: [0.0, 0.0, 0.0]                # [m] where the G-code origin lands in the world (DESIGN.md placement)
  yaw: 0.0                               # [rad] rotation of the part about world Z
gcode:
  arc_tolerance: 1.0e-05                 # [m] largest sagitta of the chords that replace a G2/G3 arc; 0.01 mm as Marlin's arc tolerance
  default_feed: 0.025                    # [m/s] feed before the file's first F word; Marlin's default, 1500 mm/min
  extruders: 1                           # [1] number of tools, T0..T(n-1); the thesis robot has one print head
  max_coordinate: 100.0                  # [m] a coordinate beyond this is refused as absurd; assumed: a print 100 m across is a mistake
  max_hotend_temperature: 300.0          # [degC] hotend targets above this are refused; assumed: the limit of a PTFE-lined hotend
  max_bed_temperature: 130.0             # [degC] bed targets above this are refused; assumed (the robot prints on the floor)
  retraction:
    length: 0.0008                       # [m] filament pulled back by G10 (M207 S); Marlin's default
    speed: 0.035                         # [m/s] filament speed of G10 (M207 F)
    zlift: 0.0                           # [m] nozzle lift of G10, undone by G11 (M207 Z)
    unretract_extra: 0.0                 # [m] extra filament pushed by G11 (M208 S)
    unretract_speed: 0.035               # [m/s] filament speed of G11 (M208 F)
    swap_length: 0.013                   # [m] filament pulled back by G10 S1 (tool swap)
motion:
  max_velocity:
    xy: 0.15                             # [m/s] nozzle speed in the horizontal plane; M203 X/Y are capped here; assumed, half the platform's limit
    z: 0.008                             # [m/s] nozzle vertical speed; M203 Z is capped here
    e: 0.12                              # [m/s] filament speed; M203 E is capped here
  max_acceleration:
    xy: 1.5                              # [m/s^2] horizontal nozzle acceleration; M201 X/Y and M204 are capped here
    z: 0.2                               # [m/s^2] vertical nozzle acceleration; M201 Z is capped here
    e: 5.0                               # [m/s^2] filament acceleration; M201 E and M204 R are capped here
  acceleration:
    print: 1.0                           # [m/s^2] acceleration of extruding moves until M204 P
    travel: 1.25                         # [m/s^2] acceleration of travel moves until M204 T
    retract: 5.0                         # [m/s^2] filament acceleration of retractions until M204 R
  junction_deviation: 1.3e-05            # [m] corner speed model (Marlin/Klipper); M205 J is capped here
  min_feed:
    print: 0.0                           # [m/s] slowest extruding feed (M205 S)
    travel: 0.0                          # [m/s] slowest travel feed (M205 T)
