// read_gcode FILE: the G-code front end alone (line reader, lexer, interpreter, arc chords)
// over a file, as a process — the same work cncjs' gcode-toolpath does in its loadFromFile,
// so that bench/compare_gcode.py can time the two side by side. Prints lines, items, seconds.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "mmprint/core/config.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/gcode/reader.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    fmt::print(stderr, "usage: read_gcode FILE\n");
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    mmprint::gcode::Reader reader(mmprint::open_source(argv[1]), argv[1],
                                  mmprint::default_config());
    std::uint64_t moves = 0, items = 0;
    while (const mmprint::gcode::Item* it = reader.next()) {
      ++items;
      moves += it->type == mmprint::gcode::Item::Type::move;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print("{{\"lines\": {}, \"items\": {}, \"moves\": {}, \"seconds\": {:.6f}}}\n",
               reader.lines(), items, moves, s);
  } catch (const mmprint::Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 2;
  }
  return 0;
}
