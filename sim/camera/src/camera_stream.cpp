#include "mmprint/sim_camera/camera_stream.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>

namespace mmprint::sim {

namespace {
constexpr int kJpegQuality = 90;  // a UVC camera's MJPEG is about this
}

CameraStream::CameraStream(const Config& config, std::uint16_t port, const std::string& address)
    : renderer_(config),
      faults_(config.sim),
      server_(address, port, {"/left.mjpg", "/right.mjpg"}),
      period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / config.sim.camera.fps))),
      latency_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(config.sim.camera.latency))),
      worker_([this] { run(); }) {}

CameraStream::~CameraStream() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void CameraStream::set_pose(const Eigen::Vector3d& pose, double time) {
  bool first = false;
  {
    std::lock_guard lock(mutex_);
    pose_ = pose;
    time_ = time;
    first = !started_;
    started_ = true;
  }
  if (first) wake_.notify_all();
}

void CameraStream::run() {
  cv::Mat image;
  const std::vector<int> params = {cv::IMWRITE_JPEG_QUALITY, kJpegQuality};
  Clock::time_point exposure;
  {
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [this] { return stop_ || started_; });
    if (stop_) return;
    exposure = Clock::now();
  }
  for (;;) {
    Eigen::Vector3d pose;
    double time = 0;
    std::uint64_t frame;
    {
      std::unique_lock lock(mutex_);
      if (wake_.wait_until(lock, exposure, [this] { return stop_; })) return;
      pose = pose_;  // the shutter: the pose the simulation last gave
      time = time_;
      frame = frame_++;
    }
    MjpegServer::Jpeg jpeg[2];
    for (int k = 0; k < 2; ++k) {
      renderer_.render(k, pose, frame, image);
      if (faults_.blackout(time)) image.setTo(cv::Scalar(0));  // sim.faults
      auto bytes = std::make_shared<std::vector<std::uint8_t>>();
      cv::imencode(".jpg", image, *bytes, params);
      jpeg[k] = std::move(bytes);
    }
    {
      std::unique_lock lock(mutex_);
      if (wake_.wait_until(lock, exposure + latency_, [this] { return stop_; })) return;
    }
    for (int k = 0; k < 2; ++k) server_.publish(static_cast<std::size_t>(k), std::move(jpeg[k]));
    // The next exposure; one the rendering made us miss is not made up (a camera never sends
    // a backlog).
    exposure += period_;
    const auto now = Clock::now();
    while (exposure + period_ < now) {
      exposure += period_;
      std::lock_guard lock(mutex_);
      ++dropped_;
    }
  }
}

std::uint64_t CameraStream::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::string CameraStream::summary() const {
  std::lock_guard lock(mutex_);
  return fmt::format("{} camera pairs exposed, {} dropped, {} frames served", frame_, dropped_,
                     server_.served());
}

}  // namespace mmprint::sim
