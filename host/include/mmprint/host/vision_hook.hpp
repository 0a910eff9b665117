// The cameras live in mmprint-vision, not in mmprint: their image processing needs OpenCV's
// imgproc and calib3d, whose libraries every other command would load at start-up for nothing
// (DESIGN.md). mmprint-vision is mmprint with the cameras installed through this hook;
// `mmprint print` hands its command line over to it when a print is to use the cameras.
#pragma once

#include <functional>
#include <memory>

#include "mmprint/core/config.hpp"
#include "mmprint/core/pose_source.hpp"

namespace mmprint::sim {
class Robot;
}

namespace mmprint::host {

// The simulated robot's cameras: frames rendered from its true pose (`fast`: the image only
// where the targets are, for --fast).
using SimulatedCameras = std::function<std::unique_ptr<PoseSource>(
    const Config& config, const sim::Robot& truth, bool fast)>;

// A real robot's cameras: vision.cameras.*.source through cv::VideoCapture; throws
// DeviceError naming a source that cannot be opened.
using CapturedCameras = std::function<std::unique_ptr<PoseSource>(const Config& config)>;

void install_simulated_cameras(SimulatedCameras cameras);
const SimulatedCameras& simulated_cameras();  // empty in mmprint itself
void install_captured_cameras(CapturedCameras cameras);
const CapturedCameras& captured_cameras();  // empty in mmprint itself

// The command line, kept by main() for the hand-over.
void remember_command_line(int argc, char** argv);
// Runs mmprint-vision (beside this executable) with the same command line; returns only if it
// cannot (with the exit status to give).
int run_with_cameras();

}  // namespace mmprint::host
