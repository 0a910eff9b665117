// mmprint-vision: mmprint with the cameras (OpenCV's imgproc, calib3d and videoio: vision/,
// drivers/camera, sim/camera). `mmprint print` hands itself over to it when a print
// uses them, and `mmprint calibrate-cameras` always, so that no other command loads OpenCV.
#include <opencv2/core/utility.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "command_line.hpp"
#include "mmprint/camera/video_frames.hpp"
#include "mmprint/sim_camera/camera_stream.hpp"
#include "mmprint/sim_camera/sim_frames.hpp"
#include "mmprint/vision/stereo_pose.hpp"

namespace {

// The simulator's MJPEG streams, as the runtime takes them.
class ServedStreams : public mmprint::runtime::CameraStreams {
 public:
  explicit ServedStreams(const mmprint::Config& c)
      : s_(c, static_cast<std::uint16_t>(c.sim.camera.stream_port)) {}
  void set_pose(const Eigen::Vector3d& pose, double time) override { s_.set_pose(pose, time); }
  std::string url(int camera) const override { return s_.url(camera); }
  std::string summary() const override { return s_.summary(); }

 private:
  mmprint::sim::CameraStream s_;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace mmprint::host;
  // A frame's work is a few small windows: OpenCV's thread pool would cost more than it
  // saves (measured: a quarter of the print's time in TBB and the scheduler), and the print
  // runs on one core.
  cv::setNumThreads(0);
  // OpenCV's own warnings (GStreamer's, a backend's that could not open a source) would come
  // before mmprint's message naming the camera's key: mmprint says what failed.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  CameraCommands with;
  with.cameras.simulated = [](const mmprint::Config& c, mmprint::runtime::TruePose truth,
                              bool fast) -> std::unique_ptr<mmprint::PoseSource> {
    return mmprint::sim::make_sim_cameras(c, std::move(truth), fast);
  };
  with.cameras.served =
      [](const mmprint::Config& c) -> std::unique_ptr<mmprint::runtime::CameraStreams> {
    return std::make_unique<ServedStreams>(c);
  };
  with.cameras.captured = [](const mmprint::Config& c) -> std::unique_ptr<mmprint::PoseSource> {
    return std::make_unique<mmprint::vision::CameraPoseSource>(
        c.vision, std::make_unique<mmprint::camera::VideoFrames>(c.vision));
  };
  with.cameras.in_view = [](const mmprint::Config& c) -> mmprint::runtime::TargetsInView {
    auto map = std::make_shared<const mmprint::vision::StereoLocaliser>(c.vision);
    return [map](const Eigen::Vector3d& pose) { return map->findable(pose); };
  };
  with.calibrate = &run_calibrate_cameras;
  return run_command_line(argc, argv, with);
}
