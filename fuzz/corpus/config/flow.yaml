gcode: {arc_tolerance: 2.0e-5, extruders: 2, retraction: {length: 0.001}}
motion: {max_velocity: {xy: 0.2}}
