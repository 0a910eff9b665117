// A 600-mm rail, two 0.3-mm layers of one perimeter: the print drives the platform 2.4 m
// (there and back twice) — the cameras' benchmark part (bench/vision_figures).
// Sliced with PrusaSlicer 2.5 on a 700 × 200 mm bed:
//   openscad -o rail600.stl rail600.scad
//   prusa-slicer --export-gcode rail600.stl -o rail600.gcode --bed-shape 0x0,700x0,700x200,0x200 \
//     --center 350,100 --layer-height 0.3 --first-layer-height 0.3 --perimeters 1 --skirts 0 \
//     --fill-density 0% --top-solid-layers 0 --bottom-solid-layers 0
cube([600, 0.9, 0.6]);
