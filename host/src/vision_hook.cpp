#include "mmprint/host/vision_hook.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "mmprint/host/commands.hpp"

namespace mmprint::host {

namespace {
SimulatedCameras& installed() {
  static SimulatedCameras cameras;
  return cameras;
}
std::vector<char*>& command_line() {
  static std::vector<char*> argv;
  return argv;
}
CapturedCameras& captured() {
  static CapturedCameras cameras;
  return cameras;
}
ServedCameras& served() {
  static ServedCameras cameras;
  return cameras;
}
}  // namespace

void install_simulated_cameras(SimulatedCameras cameras) { installed() = std::move(cameras); }
const SimulatedCameras& simulated_cameras() { return installed(); }
void install_captured_cameras(CapturedCameras cameras) { captured() = std::move(cameras); }
void install_served_cameras(ServedCameras cameras) { served() = std::move(cameras); }
const ServedCameras& served_cameras() { return served(); }
const CapturedCameras& captured_cameras() { return captured(); }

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
