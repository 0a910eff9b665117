; expect: 3:6: M203 X500 asks for 500 mm/s, above this machine's 150 mm/s (motion.max_velocity.xy): using 150 (an error with --strict)
G1 X1
M203 X500
