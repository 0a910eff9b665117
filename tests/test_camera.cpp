// The cameras through cv::VideoCapture: two recordings of the simulated cameras (MJPEG AVI,
// as a UVC camera streams) read back by VideoFrames in real time, paired, and located — the
// pose is the recording's; bad sources are named. The simulator's MJPEG streams over HTTP
// (what `mmprint sim` serves), read by the same code.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "mmprint/camera/video_frames.hpp"
#include "mmprint/core/error.hpp"
#include "mmprint/sim_camera/camera_renderer.hpp"
#include "mmprint/sim_camera/camera_stream.hpp"
#include "mmprint/sim_camera/mjpeg_server.hpp"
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

// --- the simulator's cameras served as MJPEG over HTTP (mmprint sim) ---

namespace {

// A plain HTTP client: sends `request`, reads up to `limit` bytes (or until the server closes).
std::string http(std::uint16_t port, const std::string& request, std::size_t limit = 1 << 20,
                 int timeout_ms = 2000, bool* closed = nullptr) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(port);
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
  EXPECT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  std::string got;
  char buf[65536];
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (got.size() < limit && std::chrono::steady_clock::now() < until) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) {  // the server closed (or reset) the connection
      if (closed) *closed = true;
      break;
    }
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return got;
}

}  // namespace

TEST(CameraStream, ServesPagesStreamsAndErrorsOverHttp) {
  sim::MjpegServer server("127.0.0.1", 0, {"/left.mjpg", "/right.mjpg"});
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(1), fmt::format("http://127.0.0.1:{}/right.mjpg", server.port()));
  const std::string missing = http(server.port(), "GET /nothing HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(missing.rfind("HTTP/1.0 404", 0), 0u) << missing;
  const std::string post = http(server.port(), "POST /left.mjpg HTTP/1.1\r\n\r\n");
  EXPECT_EQ(post.rfind("HTTP/1.0 405", 0), 0u) << post;
  const std::string index = http(server.port(), "GET / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(index.rfind("HTTP/1.0 200 OK", 0), 0u);
  EXPECT_NE(index.find("<img src=\"/left.mjpg\""), std::string::npos);
  EXPECT_NE(index.find("<img src=\"/right.mjpg\""), std::string::npos);
  // An endless request is cut off, not buffered without bound.
  bool cut = false;
  const std::string huge =
      http(server.port(), "GET /" + std::string(20000, 'a'), 1 << 20, 2000, &cut);
  EXPECT_EQ(huge, "");
  EXPECT_TRUE(cut) << "the server kept an overlong request's connection open";

  // The stream: each published frame is one part, its bytes as published.
  std::thread reader;
  std::string stream;
  reader = std::thread([&] {
    stream = http(server.port(), "GET /right.mjpg?x=1 HTTP/1.1\r\n\r\n", 1 << 20, 1500);
  });
  for (int i = 0; i < 100 && server.clients() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(server.clients(), 1u);
  std::vector<std::vector<std::uint8_t>> sent;
  for (int f = 0; f < 3; ++f) {
    std::vector<std::uint8_t> blob(1000 + 37 * static_cast<std::size_t>(f));
    for (std::size_t i = 0; i < blob.size(); ++i) blob[i] = static_cast<std::uint8_t>(i * 7 + f);
    sent.push_back(blob);
    server.publish(0, std::make_shared<const std::vector<std::uint8_t>>(std::vector<std::uint8_t>{1, 2, 3}));  // another stream's
    server.publish(1, std::make_shared<const std::vector<std::uint8_t>>(blob));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  reader.join();
  ASSERT_EQ(stream.rfind("HTTP/1.0 200 OK\r\n", 0), 0u) << stream.substr(0, 200);
  EXPECT_NE(stream.find("Content-Type: multipart/x-mixed-replace; boundary=mmprintframe"),
            std::string::npos);
  std::size_t at = stream.find("\r\n\r\n") + 4;
  for (const auto& blob : sent) {
    const std::string head = fmt::format(
        "--mmprintframe\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\n\r\n", blob.size());
    ASSERT_EQ(stream.compare(at, head.size(), head), 0) << stream.substr(at, 100);
    at += head.size();
    EXPECT_EQ(stream.compare(at, blob.size(),
                             std::string(reinterpret_cast<const char*>(blob.data()), blob.size())),
              0);
    at += blob.size();
    ASSERT_EQ(stream.compare(at, 2, "\r\n"), 0);
    at += 2;
  }
  EXPECT_EQ(at, stream.size());  // nothing of the other stream
  EXPECT_EQ(server.served(), 3u);

  // The port is taken now: a second server says where.
  try {
    sim::MjpegServer again("127.0.0.1", server.port(), {"/left.mjpg"});
    FAIL() << "listened twice on one port";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find(fmt::format("127.0.0.1:{}", server.port())),
              std::string::npos)
        << e.what();
  }
}

// The simulator's frames, served, are read by the capture code a real robot's cameras use:
// paired, located at the pose they were rendered at, and stamped with their exposure time.
TEST(CameraStream, IsReadByTheCaptureCodeAtTheRightTime) {
  Config c = default_config();
  sim::CameraStream stream(c, 0);
  c.vision.left.source = stream.url(0);
  c.vision.right.source = stream.url(1);
  // The platform drives at 5 cm/s: a pair stamped 10 ms wrong is located 0.5 mm off.
  const double v = 0.05;
  const auto truth = [v](double t) { return Eigen::Vector3d(0.23 + v * t, 0.012, 0.035); };
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::atomic<bool> stop{false};
  std::thread sim([&] {  // the simulation loop: 1 ms steps in real time
    for (int ms = 0; !stop && ms < 10000; ++ms) {
      std::this_thread::sleep_until(start + std::chrono::milliseconds(ms));
      stream.set_pose(truth(ms * 1e-3));
    }
  });
  struct Join {  // the simulation stops whatever the test does
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{stop, sim};
  int pairs = 0, poses = 0;
  double sum_delay = 0, max_delay = 0;
  {
    camera::VideoFrames frames(c.vision);  // reads a first frame of each: the stream runs
    EXPECT_EQ(stream.clients(), 2u);
    const vision::StereoLocaliser loc(c.vision);
    const double from = elapsed();
    while (elapsed() < from + 1.5) {
      const double now = elapsed();
      vision::FramePair pair;
      if (!frames.next(now, pair)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      ++pairs;
      const auto fix = loc.locate(pair.left, pair.right, truth(pair.exposure));
      if (!fix) continue;
      ++poses;
      // When the pose says the frame was exposed, against when the host stamped it.
      const double exposed_at = (fix->pose.x() - 0.23) / v;
      const double delay = pair.exposure - exposed_at;
      sum_delay += delay;
      max_delay = std::max(max_delay, std::abs(delay));
      EXPECT_LT(std::abs(fix->pose.y() - 0.012), 0.5e-3);
      EXPECT_LT(std::abs(fix->pose.z() - 0.035), 1e-3);
    }
  }
  EXPECT_GE(pairs, 15);  // 15 fps for 1.5 s, less what the start costs
  EXPECT_EQ(poses, pairs);
  const double mean = sum_delay / std::max(1, poses);
  RecordProperty("mean_stamp_error_ms", std::to_string(mean * 1e3));
  std::printf("pairs %d, stamps %.1f ms late on average, %.1f ms at most\n", pairs, mean * 1e3,
              max_delay * 1e3);
  // The stream adds no latency of its own beyond a few milliseconds (the host assumes the
  // camera's own, vision.latency = sim.camera.latency).
  EXPECT_LT(std::abs(mean), 0.010);
  EXPECT_LT(max_delay, 0.025);
  EXPECT_EQ(stream.dropped(), 0u);
}
