// The cameras through cv::VideoCapture: two recordings of the simulated cameras (MJPEG AVI,
// as a UVC camera streams) read back by VideoFrames in real time, paired, and located — the
// pose is the recording's; bad sources are named.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "mmprint/camera/video_frames.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/sim/camera_renderer.hpp"
#include "mmprint/vision/stereo_pose.hpp"

using namespace mmprint;
namespace fs = std::filesystem;

namespace {

// `frames` frames of each camera at `pose`, 15 frames a second.
std::pair<std::string, std::string> record(const Config& c, const Eigen::Vector3d& pose,
                                           int frames) {
  const fs::path dir = fs::temp_directory_path() / ("mmprint_camera_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const sim::CameraRenderer renderer(c);
  std::string names[2] = {(dir / "left.avi").string(), (dir / "right.avi").string()};
  for (int k = 0; k < 2; ++k) {
    // In colour, as a camera sends it (and OpenCV 4.6's own MJPEG writer fails on grey).
    cv::VideoWriter w(names[k], cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      15.0, cv::Size(640, 480), true);
    EXPECT_TRUE(w.isOpened());
    for (int f = 0; f < frames; ++f) {
      cv::Mat img, bgr;
      renderer.render(k, pose, static_cast<std::uint64_t>(f), img);
      cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
      w.write(bgr);
    }
  }
  return {names[0], names[1]};
}

}  // namespace

TEST(Camera, SourcesAreDevicesOrPaths) {
  EXPECT_TRUE(camera::SourceSpec::parse("0").device);
  EXPECT_EQ(camera::SourceSpec::parse("12").index, 12);
  EXPECT_FALSE(camera::SourceSpec::parse("left.avi").device);
  EXPECT_FALSE(camera::SourceSpec::parse("http://127.0.0.1:8081/left.mjpg").device);
  EXPECT_FALSE(camera::SourceSpec::parse("").device);
}

TEST(Camera, RecordingsPlayBackPairedAndGiveTheirPose) {
  Config c = default_config();
  const Eigen::Vector3d truth(0.23, 0.012, 0.035);
  const auto [left, right] = record(c, truth, 12);
  c.vision.left.source = left;
  c.vision.right.source = right;
  camera::VideoFrames frames(c.vision);
  const vision::StereoLocaliser loc(c.vision);
  const auto start = std::chrono::steady_clock::now();
  int pairs = 0, poses = 0;
  double last_exposure = -1e9;
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(1200)) {
    const double now =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    vision::FramePair pair;
    if (!frames.next(now, pair)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    ++pairs;
    EXPECT_EQ(pair.left.type(), CV_8UC1);
    EXPECT_GT(pair.exposure, last_exposure);  // in order
    EXPECT_LE(pair.exposure, now - c.vision.latency + 1e-9);
    last_exposure = pair.exposure;
    const auto fix = loc.locate(pair.left, pair.right, truth + Eigen::Vector3d(0.003, 0.002, 0.01));
    if (!fix) continue;
    ++poses;
    // Through JPEG and back: within a few tenths of a millimetre.
    EXPECT_LT((fix->pose.head<2>() - truth.head<2>()).norm(), 0.5e-3) << fix->pose.transpose();
    EXPECT_LT(std::abs(fix->pose.z() - truth.z()), 1e-3);
  }
  EXPECT_GE(pairs, 6);  // 15 a second, in real time
  EXPECT_EQ(poses, pairs);
}

TEST(Camera, BadSourcesAreNamed) {
  Config c = default_config();
  c.vision.left.source = "/nonexistent/left.avi";
  c.vision.right.source = "/nonexistent/right.avi";
  try {
    camera::VideoFrames frames(c.vision);
    FAIL() << "opened a missing file";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("vision.cameras.left.source"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open '/nonexistent/left.avi'"), std::string::npos)
        << e.what();
  }
  // A recording of another size than the calibration.
  const auto [left, right] = record(c, Eigen::Vector3d::Zero(), 2);
  c.vision.left.source = left;
  c.vision.right.source = right;
  c.vision.left.resolution[0] = 800;
  c.vision.left.resolution[1] = 600;
  c.vision.left.intrinsics[2] = 399.5;
  c.vision.left.intrinsics[3] = 299.5;
  try {
    camera::VideoFrames frames(c.vision);
    FAIL() << "took 640 x 480 frames for 800 x 600";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("gives 640 x 480 frames"), std::string::npos) << e.what();
  }
}
