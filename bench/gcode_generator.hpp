// A synthetic slicer-like G-code job for benchmarks: layers of perimeters, zig-zag infill,
// arcs (G2/G3), retractions, travels, feature and layer comments; deterministic.
#pragma once

#include <cstdint>
#include <string>

namespace mmprint::bench {

// Appends about `lines` lines of G-code to `out` (in whole layers' worth of moves).
void generate_gcode(std::string& out, std::uint64_t lines);

}  // namespace mmprint::bench
