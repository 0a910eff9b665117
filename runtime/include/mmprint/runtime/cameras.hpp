// The cameras a print may use, handed to the runtime by the executable that has them: their
// image processing needs OpenCV's imgproc and calib3d, whose libraries every other command
// would load at start-up for nothing (+63 MB resident, +170 ms before main). mmprint itself has
// none of these; mmprint-vision fills them in (host/vision_main.cpp).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "mmprint/core/config.hpp"
#include "mmprint/core/pose_source.hpp"

namespace mmprint::runtime {

// The simulated platform's true (x_q, y_q, θ_q) now.
using TruePose = std::function<Eigen::Vector3d()>;

// `mmprint sim`'s cameras: frames rendered from the simulated platform's true pose and served
// as MJPEG streams (what a real robot's cameras look like to the host).
class CameraStreams {
 public:
  virtual ~CameraStreams() = default;
  // From the simulation at each step: the true pose at `time` [s] of the simulation (the
  // cameras keep their own time, starting at the first call; sim.faults' blackouts go by it).
  virtual void set_pose(const Eigen::Vector3d& pose, double time) = 0;
  virtual std::string url(int camera) const = 0;  // 0 left, 1 right
  virtual std::string summary() const = 0;
};

// How many targets of the map the platform's pose (x_q, y_q, θ_q) puts in view of both
// cameras: two or more give a pose.
using TargetsInView = std::function<int(const Eigen::Vector3d& pose)>;

struct Cameras {
  // The simulated robot's cameras, rendered from its true pose (`fast`: the image only where
  // the targets are, for --fast).
  std::function<std::unique_ptr<PoseSource>(const Config&, TruePose, bool fast)> simulated;
  // A real robot's cameras: vision.cameras.*.source through cv::VideoCapture; throws
  // DeviceError naming a source that cannot be opened.
  std::function<std::unique_ptr<PoseSource>(const Config&)> captured;
  // The simulated cameras served on 127.0.0.1:sim.camera.stream_port; throws DeviceError when
  // it cannot listen there.
  std::function<std::unique_ptr<CameraStreams>(const Config&)> served;
  // The cameras' view of the map (vision.cameras, vision.targets), for `mmprint check`.
  std::function<TargetsInView(const Config&)> in_view;
};

}  // namespace mmprint::runtime
