// gen_gcode OUT.gcode LINES: writes the benchmark job of gcode_generator.cpp to a file, in
// pieces, so that files larger than memory can be made (the 1 GB memory test).
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "gcode_generator.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    fmt::print(stderr, "usage: gen_gcode OUT.gcode LINES\n");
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
