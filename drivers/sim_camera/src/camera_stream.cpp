#include "mmprint/sim/camera_stream.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>

namespace mmprint::sim {

namespace {
constexpr int kJpegQuality = 90;  // a UVC camera's MJPEG is about this
}

CameraStream::CameraStream(const Config& config, std::uint16_t port, const std::string& address)
    : renderer_(config),
      server_(address, port, {"/left.mjpg", "/right.mjpg"}),
      period_(1.0 / config.sim.camera.fps),
      latency_(config.sim.camera.latency),
      worker_([this] { run(); }) {}

CameraStream::~CameraStream() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void CameraStream::tick(double time, const Eigen::Vector3d& pose) {
  if (started_ && time + 1e-9 < next_) return;
  next_ = started_ && time < next_ + period_ ? next_ + period_ : time + period_;
  started_ = true;
  const auto due = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(latency_));
  {
    std::lock_guard lock(mutex_);
    // A pair still waiting to be rendered is one the cameras could not deliver: the newest
    // goes instead (a camera never sends a backlog).
    if (!jobs_.empty()) {
      dropped_ += jobs_.size();
      jobs_.clear();
    }
    jobs_.push_back({due, pose, frame_++});
  }
  wake_.notify_one();
}

void CameraStream::run() {
  cv::Mat image;
  const std::vector<int> params = {cv::IMWRITE_JPEG_QUALITY, kJpegQuality};
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      job = jobs_.front();
      jobs_.pop_front();
    }
    MjpegServer::Jpeg jpeg[2];
    for (int k = 0; k < 2; ++k) {
      renderer_.render(k, job.pose, job.frame, image);
      auto bytes = std::make_shared<std::vector<std::uint8_t>>();
      cv::imencode(".jpg", image, *bytes, params);
      jpeg[k] = std::move(bytes);
    }
    {
      std::unique_lock lock(mutex_);
      if (wake_.wait_until(lock, job.due, [this] { return stop_; })) return;
    }
    for (int k = 0; k < 2; ++k) server_.publish(static_cast<std::size_t>(k), std::move(jpeg[k]));
  }
}

std::uint64_t CameraStream::exposed() const {
  std::lock_guard lock(mutex_);
  return frame_;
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
