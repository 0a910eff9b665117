// A synthetic slicer-like G-code job for benchmarks: layers of perimeters, zig-zag infill,
// arcs (G2/G3), retractions, travels, feature and layer comments; deterministic.
#pragma once

#include <cstdint>
#include <string>

namespace mmprint::bench {

// Appends about `lines` lines of G-code to `out` (in whole layers' worth of moves).
void generate_gcode(std::string& out, std::uint64_t lines);

// Appends a printable part of about `moves` extruding moves: a round tube as a slicer writes
// it — three perimeters a layer (more for a larger job, to stay under 80 mm tall), each a circle of 0.3 mm chords (a finely tessellated model),
// a retraction and a travel between them, a layer change every 0.2 mm. Every move is short
// (a few control periods), which is what fine detail costs a planner.
void generate_part(std::string& out, std::uint64_t moves);

}  // namespace mmprint::bench
