# mmprint effective configuration (SI units: m, s, rad, degC).
# Every key may be given in a --config file; absent keys keep these values.
part:
  origin: [0.0, 0.0, 0.0]                # [m] where the G-code origin lands in the world
  yaw: 0.0                               # [rad] rotation of the part about world Z
gcode:
  arc_tolerance: 1.0e-05                 # [m] largest sagitta of the chords that replace a G2/G3 arc
  default_feed: 0.025                    # [m/s] feed before the file's first F word
  extruders: 1                           # [1] number of tools, T0..T(n-1)
  max_coordinate: 100.0                  # [m] a coordinate beyond this is refused as absurd
  max_hotend_temperature: 300.0          # [degC] hotend targets above this are refused
  max_bed_temperature: 130.0             # [degC] bed targets above this are refused
  retraction:
    length: 0.0008                       # [m] filament pulled back by G10 (M207 S)
    speed: 0.035                         # [m/s] filament speed of G10 (M207 F)
    zlift: 0.0                           # [m] nozzle lift of G10, undone by G11 (M207 Z)
    unretract_extra: 0.0                 # [m] extra filament pushed by G11 (M208 S)
    unretract_speed: 0.035               # [m/s] filament speed of G11 (M208 F)
    swap_length: 0.013                   # [m] filament pulled back by G10 S1 (tool swap)
motion:
  max_velocity:
    xy: 0.15                             # [m/s] nozzle speed in the horizontal plane; M203 X/Y are capped here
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
