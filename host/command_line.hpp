// mmprint's command line, shared by the two executables (host/main.cpp, host/vision_main.cpp).
#pragma once

#include "mmprint/host/vision_hook.hpp"

namespace mmprint::host {

// `mmprint calibrate-cameras`: mmprint-vision's own; null in mmprint, which hands the command
// over to mmprint-vision.
using CalibrateCommand = int (*)(const CalibrateCamerasOptions&);

// Parses the command line and runs the command; returns the exit status.
int run_command_line(int argc, char** argv, CalibrateCommand calibrate);

}  // namespace mmprint::host
