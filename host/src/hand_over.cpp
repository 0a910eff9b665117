// The hand-over to mmprint-vision: the commands that need the cameras run there (no
// OpenCV in mmprint's start-up), with the same command line.

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "mmprint/host/commands.hpp"

namespace mmprint::host {

namespace {
std::vector<char*>& command_line() {
  static std::vector<char*> argv;
  return argv;
}
}  // namespace

void remember_command_line(int argc, char** argv) {
  command_line().assign(argv, argv + argc);
  command_line().push_back(nullptr);
}

int run_with_cameras() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path exe =
      (ec ? std::filesystem::path(".") : self.parent_path()) / "mmprint-vision";
  std::vector<char*> argv = command_line();
  if (argv.size() < 2) {
    fmt::print(stderr, "mmprint: internal error: no command line to hand over\n");
    return kExitInternal;
  }
  ::execv(exe.c_str(), argv.data());
  fmt::print(stderr,
             "mmprint: cannot run {} for the cameras: {} (it is built beside mmprint; or print "
             "without them: --no-vision)\n",
             exe.string(), std::strerror(errno));
  return kExitInternal;
}

}  // namespace mmprint::host
