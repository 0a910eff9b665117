#include "mmprint/camera/video_frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mmprint/core/error.hpp"

namespace mmprint::camera {

SourceSpec SourceSpec::parse(const std::string& text) {
  SourceSpec s;
  s.path = text;
  if (!text.empty() && text.size() <= 3 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    s.device = true;
    s.index = std::stoi(text);
  }
  return s;
}

VideoFrames::VideoFrames(const VisionConfig& config, double pair_window)
    : window_(pair_window), latency_(config.latency) {
  const CameraConfig* cfg[2] = {&config.left, &config.right};
  for (int k = 0; k < 2; ++k) {
    Camera& c = cams_[k];
    c.key = k == 0 ? "vision.cameras.left.source" : "vision.cameras.right.source";
    c.source = cfg[k]->source;
    if (c.source.empty())
      throw DeviceError(c.key,
                        "is empty: name the camera (a device index such as 0, a file, a URL)");
    const SourceSpec spec = SourceSpec::parse(c.source);
    const bool opened = spec.device ? c.capture.open(spec.index, cv::CAP_V4L2)
                                    : c.capture.open(spec.path, cv::CAP_FFMPEG);
    if (!opened)
      throw DeviceError(c.key,
                        fmt::format("cannot open '{}' (a device index, a video file or a URL "
                                    "that FFmpeg can read)",
                                    c.source));
    if (spec.device) {
      c.capture.set(cv::CAP_PROP_FRAME_WIDTH, cfg[k]->resolution[0]);
      c.capture.set(cv::CAP_PROP_FRAME_HEIGHT, cfg[k]->resolution[1]);
    }
    c.file = !spec.device && c.capture.get(cv::CAP_PROP_FRAME_COUNT) > 0;
    c.fps = c.capture.get(cv::CAP_PROP_FPS);
    // The first frame here: its size must be the calibrated one.
    cv::Mat first;
    if (!c.capture.read(first) || first.empty())
      throw DeviceError(c.key, fmt::format("'{}' gives no frame", c.source));
    const int w = static_cast<int>(cfg[k]->resolution[0]),
              h = static_cast<int>(cfg[k]->resolution[1]);
    if (first.cols != w || first.rows != h)
      throw DeviceError(c.key, fmt::format("'{}' gives {} x {} frames; the calibration "
                                           "(vision.cameras.*.resolution) is for {} x {}",
                                           c.source, first.cols, first.rows, w, h));
  }
  for (Camera& c : cams_) c.reader = std::thread([this, &c] { run(c); });
}

VideoFrames::~VideoFrames() {
  stop_ = true;
  for (Camera& c : cams_)
    if (c.reader.joinable()) c.reader.join();
}

void VideoFrames::run(Camera& c) {
  cv::Mat frame, grey;
  const auto start = Clock::now();
  std::uint64_t n = 0;
  while (!stop_) {
    if (c.file && c.fps > 0)  // a recording plays at its own rate
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(static_cast<double>(n) / c.fps)));
    if (!c.capture.read(frame) || frame.empty()) {
      if (c.file) break;  // the end of the recording
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const Clock::time_point at = Clock::now();
    if (frame.channels() == 3)
      cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    else
      frame.copyTo(grey);
    {
      std::lock_guard lock(c.mutex);
      grey.copyTo(c.latest);
      c.read_at = at;
      ++c.serial;
    }
    ++c.count;
    ++n;
  }
}

bool VideoFrames::next(double now, vision::FramePair& out) {
  Camera& l = cams_[0];
  Camera& r = cams_[1];
  std::scoped_lock lock(l.mutex, r.mutex);
  // After the lock: no frame read later than this instant can be in the pair.
  const Clock::time_point host_now = Clock::now();
  if (l.serial == l.taken || r.serial == r.taken) return false;  // one has nothing new
  const double apart = std::chrono::duration<double>(l.read_at - r.read_at).count();
  if (std::abs(apart) > window_) {
    // Not one moment: the older one is dropped, the pair waits for its partner's next frame.
    (apart < 0 ? l.taken : r.taken) = (apart < 0 ? l.serial : r.serial);
    return false;
  }
  l.taken = l.serial;
  r.taken = r.serial;
  out.left = l.latest.clone();
  out.right = r.latest.clone();
  out.truth.reset();
  // The mean read time, back from the host's clock into the plant's, less the latency.
  const double age = std::chrono::duration<double>(host_now - l.read_at).count() + 0.5 * apart;
  out.exposure = now - age - latency_;
  return true;
}

}  // namespace mmprint::camera
