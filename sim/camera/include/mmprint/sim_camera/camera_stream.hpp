// The simulated cameras as a real robot's would be seen: `mmprint sim` renders both cameras'
// frames from the platform's true pose, encodes them as JPEG and serves them as two MJPEG
// streams on 127.0.0.1 (MjpegServer), so that a print on the sim's link reads them with the
// same capture code (drivers/camera, cv::VideoCapture) as a real robot's USB cameras.
//
// The cameras keep their own time, as real ones do: a pair exposed every 1/sim.camera.fps on
// the wall clock at the pose the simulation last gave (set_pose), published
// sim.camera.latency after its exposure (rendered and encoded in that time on their own
// thread); the host, as with a real camera, knows only when it arrived.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "mmprint/core/config.hpp"
#include "mmprint/sim/faults.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/sim_camera/mjpeg_server.hpp"

namespace mmprint::sim {

class CameraStream {
 public:
  // Serves on `address`:`port` (port 0: a free one) /left.mjpg and /right.mjpg; throws
  // DeviceError when it cannot listen there.
  CameraStream(const Config& config, std::uint16_t port, const std::string& address = "127.0.0.1");
  ~CameraStream();
  CameraStream(const CameraStream&) = delete;
  CameraStream& operator=(const CameraStream&) = delete;

  // From the simulation, as often as it steps: the platform's true (x_q, y_q, θ_q) at `time`
  // [s] of the simulation (sim.faults' clock: a camera_blackout then). The first call starts
  // the cameras. Returns at once.
  void set_pose(const Eigen::Vector3d& pose, double time = 0);

  std::string url(int camera) const { return server_.url(static_cast<std::size_t>(camera)); }
  std::uint16_t port() const { return server_.port(); }
  std::size_t clients() const { return server_.clients(); }
  std::uint64_t dropped() const;  // pairs not exposed: the renderer was still busy
  std::string summary() const;

 private:
  using Clock = std::chrono::steady_clock;
  void run();
  CameraRenderer renderer_;
  Faults faults_;  // sim.faults: the blackouts
  MjpegServer server_;
  Clock::duration period_, latency_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Eigen::Vector3d pose_ = Eigen::Vector3d::Zero();
  double time_ = 0;  // [s] the simulation's, at pose_
  bool started_ = false, stop_ = false;
  std::uint64_t frame_ = 0, dropped_ = 0;
  std::thread worker_;
};

}  // namespace mmprint::sim
