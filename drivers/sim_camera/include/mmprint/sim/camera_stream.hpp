// The simulated cameras as a real robot's would be seen: `mmprint sim` renders both cameras'
// frames from the platform's true pose, encodes them as JPEG and serves them as two MJPEG
// streams on 127.0.0.1 (MjpegServer), so that a print on the sim's link reads them with the
// same capture code (drivers/camera, cv::VideoCapture) as a real robot's USB cameras.
//
// Frames every 1/sim.camera.fps of the simulation's clock; each is published
// sim.camera.latency after its exposure (the rendering and encoding happen in that time, on
// their own thread); the host, as with a real camera, knows only when it arrived.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "mmprint/core/config.hpp"
#include "mmprint/sim/camera_renderer.hpp"
#include "mmprint/sim/mjpeg_server.hpp"

namespace mmprint::sim {

class CameraStream {
 public:
  // Serves on `address`:`port` (port 0: a free one) /left.mjpg and /right.mjpg; throws
  // DeviceError when it cannot listen there.
  CameraStream(const Config& config, std::uint16_t port, const std::string& address = "127.0.0.1");
  ~CameraStream();
  CameraStream(const CameraStream&) = delete;
  CameraStream& operator=(const CameraStream&) = delete;

  // From the simulation loop, as often as it steps: `time` its clock [s], `pose` the platform's
  // true (x_q, y_q, θ_q). Exposes a pair when one is due; returns at once.
  void tick(double time, const Eigen::Vector3d& pose);

  std::string url(int camera) const { return server_.url(static_cast<std::size_t>(camera)); }
  std::uint16_t port() const { return server_.port(); }
  std::size_t clients() const { return server_.clients(); }
  std::uint64_t exposed() const;  // pairs exposed
  std::uint64_t dropped() const;  // pairs not served: the renderer was still busy
  std::string summary() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Job {
    Clock::time_point due;  // exposure + latency, on the wall clock
    Eigen::Vector3d pose;
    std::uint64_t frame;
  };
  void run();
  CameraRenderer renderer_;
  MjpegServer server_;
  double period_, latency_;
  double next_ = 0;
  bool started_ = false;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;
  bool stop_ = false;
  std::uint64_t frame_ = 0, dropped_ = 0;
  std::thread worker_;
};

}  // namespace mmprint::sim
