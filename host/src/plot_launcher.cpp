// `mmprint plot` runs in its own executable, mmprint-plot beside mmprint (built from plot/):
// the drawing libraries load their own shared libraries at start-up, and every other command —
// `check` of a ten-line file takes 4.5 ms — would pay for them (keep such libraries
// to the commands that use them). mmprint parses and checks the command line, then hands over
// with exec; the arguments' order is mmprint-plot's (plot/main.cpp).
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/host/commands.hpp"
#include "mmprint/host/plot.hpp"

namespace mmprint::host {

bool parse_plot_size(std::string_view text, int& width, int& height) {
  const std::size_t x = text.find_first_of("xX");
  if (x == text.npos) return false;
  int w = 0, h = 0;
  const std::string_view a = text.substr(0, x), b = text.substr(x + 1);
  const auto ra = std::from_chars(a.data(), a.data() + a.size(), w);
  const auto rb = std::from_chars(b.data(), b.data() + b.size(), h);
  if (ra.ec != std::errc() || ra.ptr != a.data() + a.size() || rb.ec != std::errc() ||
      rb.ptr != b.data() + b.size())
    return false;
  if (w < plot::kMinWidth || h < plot::kMinHeight || w > plot::kMaxSize || h > plot::kMaxSize)
    return false;
  width = w;
  height = h;
  return true;
}

int launch_plot(const plot::Options& o) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path exe =
      (ec ? std::filesystem::path(".") : self.parent_path()) / "mmprint-plot";
  std::vector<std::string> args = {
      exe.string(), o.csv, o.output, o.config, std::to_string(o.width), std::to_string(o.height),
      o.truth};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(exe.c_str(), argv.data());
  fmt::print(stderr, "mmprint: cannot run {}: {} (it is built beside mmprint)\n", exe.string(),
             std::strerror(errno));
  return kExitInternal;
}

}  // namespace mmprint::host
