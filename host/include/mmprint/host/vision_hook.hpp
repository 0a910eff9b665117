// The cameras live in mmprint-vision, not in mmprint: their image processing needs OpenCV's
// imgproc and calib3d, whose libraries every other command would load at start-up for nothing
// (DESIGN.md). mmprint-vision is mmprint with the cameras installed through this hook;
// `mmprint print` hands its command line over to it when a print is to use the cameras.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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

// `mmprint sim`'s cameras: frames rendered from the simulated platform's true pose and served
// as MJPEG streams (what a real robot's cameras look like to the host: a print on the sim's
// link reads them through CapturedCameras with vision.cameras.*.source set to their URLs).
class CameraStreams {
 public:
  virtual ~CameraStreams() = default;
  // From the simulation at each step: the platform's true (x_q, y_q, θ_q) now (the cameras
  // keep their own time, starting at the first call).
  virtual void set_pose(const Eigen::Vector3d& pose) = 0;
  virtual std::string url(int camera) const = 0;  // 0 left, 1 right
  virtual std::string summary() const = 0;
};
// Serves on 127.0.0.1:sim.camera.stream_port; throws DeviceError when it cannot listen there.
using ServedCameras = std::function<std::unique_ptr<CameraStreams>(const Config& config)>;

void install_simulated_cameras(SimulatedCameras cameras);
const SimulatedCameras& simulated_cameras();  // empty in mmprint itself
void install_captured_cameras(CapturedCameras cameras);
const CapturedCameras& captured_cameras();  // empty in mmprint itself
void install_served_cameras(ServedCameras cameras);
const ServedCameras& served_cameras();  // empty in mmprint itself

// `mmprint calibrate-cameras`: the stereo pair's calibration from chessboard views (image files,
// or live from the configuration's cameras), written into a configuration file. Runs in
// mmprint-vision (calib3d, imgcodecs, videoio); mmprint hands the command over.
struct CalibrateCamerasOptions {
  std::vector<std::string> left, right;  // image files of each camera, paired in order
  bool live = false;          // --live: views taken from vision.cameras.*.source
  int views = 15;             // --views: how many, live
  double timeout = 120;       // [s] --timeout: live, give up without a new view for this long
  int cols = 9, rows = 6;     // --board COLSxROWS: inner corners
  double square = 0.025;      // [m] --square: a square's side
  std::string config;         // --config F: the configuration the calibration goes into
  std::string output;         // -o OUT.yaml (may be F itself)
  std::string pictures;       // --pictures DIR: each view with the corners found
  bool quiet = false;
};
int run_calibrate_cameras(const CalibrateCamerasOptions& options);  // mmprint-vision's

// The command line, kept by main() for the hand-over.
void remember_command_line(int argc, char** argv);
// Runs mmprint-vision (beside this executable) with the same command line; returns only if it
// cannot (with the exit status to give).
int run_with_cameras();

}  // namespace mmprint::host
