// The cameras through cv::VideoCapture (OpenCV's videoio: devices through V4L2, files and URLs
// such as an MJPEG stream through FFmpeg — not "any backend": GStreamer's and the others'
// probing leaks and prints): the frame source of a real robot's pose. Each camera is read by its
// own thread as fast as it delivers (a live camera must be read at its rate or its driver buffers
// stale frames); the newest frame of each, stamped with the host's monotonic clock when it
// was read, waits for the print loop. A pair is two frames read within `pair_window` of each
// other; its exposure is their mean read time less vision.latency, in the plant's clock.
//
// A file is read at the frame rate it declares (a recording plays back in real time).
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>

#include "mmprint/core/config.hpp"
#include "mmprint/vision/camera_pose_source.hpp"

namespace mmprint::camera {

// What cv::VideoCapture is given for a source text: a device index for digits ("0"), else the
// text itself (a file, a URL).
struct SourceSpec {
  bool device = false;
  int index = 0;
  std::string path;
  static SourceSpec parse(const std::string& text);
};

class VideoFrames : public vision::FrameSource {
 public:
  // Opens both cameras of `config` (vision.cameras.*.source); throws DeviceError naming the
  // key and the source when one cannot be opened or gives a frame of another size than
  // vision.cameras.*.resolution.
  explicit VideoFrames(const VisionConfig& config, double pair_window = 0.02);
  ~VideoFrames() override;
  VideoFrames(const VideoFrames&) = delete;
  VideoFrames& operator=(const VideoFrames&) = delete;

  bool next(double now, vision::FramePair& out) override;
  std::uint64_t frames(int camera) const { return cams_[camera].count.load(); }

 private:
  using Clock = std::chrono::steady_clock;
  struct Camera {
    cv::VideoCapture capture;
    std::thread reader;
    mutable std::mutex mutex;
    cv::Mat latest;  // grey
    Clock::time_point read_at;
    std::uint64_t serial = 0, taken = 0;
    std::atomic<std::uint64_t> count{0};
    std::string key, source;
    bool file = false;
    double fps = 0;
  };
  void run(Camera& c);
  Camera cams_[2];
  std::atomic<bool> stop_{false};
  double window_, latency_;
};

}  // namespace mmprint::camera
