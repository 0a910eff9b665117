// gen_gcode OUT.gcode LINES: writes the benchmark job of gcode_generator.cpp to a file, in
// pieces, so that files larger than memory can be made (the 1 GB memory test).
// gen_gcode --part OUT.gcode MOVES: the printable part of generate_part() (the dry-run
// benchmark).
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "gcode_generator.hpp"

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--part") {
    std::string part;
    mmprint::bench::generate_part(part, std::strtoull(argv[3], nullptr, 10));
    std::FILE* f = std::fopen(argv[2], "wb");
    if (!f || std::fwrite(part.data(), 1, part.size(), f) != part.size()) {
      fmt::print(stderr, "gen_gcode: cannot write {}\n", argv[2]);
      return 1;
    }
    return std::fclose(f) == 0 ? 0 : 1;
  }
  if (argc != 3) {
    fmt::print(stderr, "usage: gen_gcode OUT.gcode LINES | gen_gcode --part OUT.gcode MOVES\n");
    return 1;
  }
  const unsigned long long lines = std::strtoull(argv[2], nullptr, 10);
  std::FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    fmt::print(stderr, "gen_gcode: cannot create {}\n", argv[1]);
    return 1;
  }
  // One chunk of ~1 M lines repeated: the same moves layer after layer, which is what a
  // tall print looks like; each repetition ends with the program's closing lines.
  std::string chunk;
  const unsigned long long per = std::min(lines, 1000000ull);
  mmprint::bench::generate_gcode(chunk, per);
  unsigned long long written = 0;
  while (written < lines) {
    if (std::fwrite(chunk.data(), 1, chunk.size(), f) != chunk.size()) {
      fmt::print(stderr, "gen_gcode: write failed\n");
      return 1;
    }
    written += per;
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
