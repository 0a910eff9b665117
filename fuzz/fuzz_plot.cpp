// libFuzzer target: `mmprint plot` on arbitrary CSV text — its reader (header, cells, short
// rows) and everything drawn from what it accepts (extents, ticks, paths, SVG). Any input must
// end in an exit code, never a crash; a failed run must leave no output behind.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "mmprint/plot/plot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("mmprint_fuzz_plot_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  const std::string csv = dir + "/in.csv", svg = dir + "/out.svg";
  std::FILE* f = std::fopen(csv.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  std::filesystem::remove(svg);
  mmprint::plot::Options o;
  o.csv = csv;
  o.output = svg;
  o.width = 640;
  o.height = 480;
  const int code = mmprint::plot::run_plot(o);
  if (code != mmprint::kExitOk && std::filesystem::exists(svg)) std::abort();
  if (code == mmprint::kExitOk && !std::filesystem::exists(svg)) std::abort();
  return 0;
}
