// mmprint's command line, shared by the two executables (host/main.cpp, host/vision_main.cpp).
#pragma once

#include "mmprint/host/commands.hpp"
#include "mmprint/runtime/cameras.hpp"

namespace mmprint::host {

// What the executable has of the cameras: none in mmprint (it hands the commands that use
// them over to mmprint-vision), all of them and calibrate-cameras in mmprint-vision.
struct CameraCommands {
  runtime::Cameras cameras;
  int (*calibrate)(const CalibrateCamerasOptions&) = nullptr;
};

// Parses the command line and runs the command; returns the exit status.
int run_command_line(int argc, char** argv, const CameraCommands& cameras);

}  // namespace mmprint::host
