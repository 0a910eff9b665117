// The cameras through cv::VideoCapture: two recordings of the simulated cameras (MJPEG AVI,
// as a UVC camera streams) read back by VideoFrames in real time, paired, and located — the
// pose is the recording's; bad sources are named. The simulator's MJPEG streams over HTTP
// (what `mmprint sim` serves), read by the same code.
#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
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

// A socket connected to the server on the loopback (-1 when none could be made).
int connect_to(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  if (fd < 0) return -1;
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(port);
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
  return fd;
}

void send_all(int fd, const std::string& bytes) {
  EXPECT_EQ(::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(bytes.size()));
}

// Reads from `fd` until `limit` bytes came, what came holds `until` (when not empty), the
// server closed the connection (then *closed is set) or timeout_ms passed.
std::string receive(int fd, int timeout_ms, const std::string& until = "",
                    std::size_t limit = 1 << 20, bool* closed = nullptr) {
  std::string got;
  char buf[65536];
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (got.size() < limit && std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 5) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, std::min(sizeof buf, limit - got.size()), 0);
    if (n <= 0) {  // the server closed (or reset) the connection
      if (closed) *closed = true;
      break;
    }
    const std::size_t from = got.size() > until.size() ? got.size() - until.size() : 0;
    got.append(buf, static_cast<std::size_t>(n));
    if (!until.empty() && got.find(until, from) != std::string::npos) break;
  }
  return got;
}

// A plain HTTP client: sends `request`, reads up to `limit` bytes (or until the server closes).
std::string http(std::uint16_t port, const std::string& request, std::size_t limit = 1 << 20,
                 int timeout_ms = 2000, bool* closed = nullptr) {
  const int fd = connect_to(port);
  if (fd < 0) return "";
  send_all(fd, request);
  std::string got = receive(fd, timeout_ms, "", limit, closed);
  ::close(fd);
  return got;
}

sim::MjpegServer::Jpeg frame(const std::string& bytes) {
  return std::make_shared<const std::vector<std::uint8_t>>(bytes.begin(), bytes.end());
}

// What a stream carries for a frame of `bytes`.
std::string part(const std::string& bytes) {
  return fmt::format(
      "--mmprintframe\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\n\r\n{}\r\n",
      bytes.size(), bytes);
}

// Waits up to `timeout_ms` for `done()`; says whether it came.
template <class F>
bool wait_for(F done, int timeout_ms = 2000) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The CPU time the whole process (every thread) has used, user and system.
double process_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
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
  reader = std::thread(
      [&] { stream = http(server.port(), "GET /right.mjpg?x=1 HTTP/1.1\r\n\r\n", 1 << 20, 1500); });
  for (int i = 0; i < 100 && server.clients() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(server.clients(), 1u);
  std::vector<std::vector<std::uint8_t>> sent;
  for (int f = 0; f < 3; ++f) {
    std::vector<std::uint8_t> blob(1000 + 37 * static_cast<std::size_t>(f));
    for (std::size_t i = 0; i < blob.size(); ++i) blob[i] = static_cast<std::uint8_t>(i * 7 + f);
    sent.push_back(blob);
    server.publish(0, std::make_shared<const std::vector<std::uint8_t>>(
                          std::vector<std::uint8_t>{1, 2, 3}));  // another stream's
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

// --- the camera server's resources bounded (issue 18) ---

// At most max_clients connections: one more is answered 503 at once and closed, and the
// clients already streamed to are not disturbed; a slot freed is taken again.
TEST(CameraStream, ConnectionsOverTheCapAreAnswered503AndTheFirstStillStream) {
  sim::MjpegLimits limits;
  limits.max_clients = 4;
  sim::MjpegServer server("127.0.0.1", 0, {"/left.mjpg"}, limits);
  const std::string get = "GET /left.mjpg HTTP/1.1\r\n\r\n";
  std::vector<int> first;
  for (std::size_t k = 0; k < limits.max_clients; ++k) {
    first.push_back(connect_to(server.port()));
    send_all(first.back(), get);
  }
  ASSERT_TRUE(wait_for([&] { return server.clients() == 4; })) << server.clients();
  for (int k = 0; k < 3; ++k) {
    bool closed = false;
    const std::string busy = http(server.port(), get, 1 << 20, 2000, &closed);
    EXPECT_EQ(busy.rfind("HTTP/1.0 503 Service Unavailable\r\n", 0), 0u) << busy.substr(0, 200);
    EXPECT_NE(busy.find("\r\nRetry-After: 5\r\n"), std::string::npos) << busy;
    // Before the cap, this client was streamed to and held until the read's 2 s ran out.
    EXPECT_TRUE(closed) << "a client over the cap was left open";
  }
  EXPECT_EQ(server.refused(), 3u);
  EXPECT_EQ(server.connections(), 4u);
  EXPECT_EQ(server.clients(), 4u);

  server.publish(0, frame("frame one"));
  for (const int fd : first) {
    const std::string got = receive(fd, 2000, part("frame one"));
    EXPECT_EQ(got.rfind("HTTP/1.0 200 OK\r\n", 0), 0u) << got.substr(0, 200);
    EXPECT_NE(got.find(part("frame one")), std::string::npos) << got;
  }
  // A viewer leaves: its slot is free once the server has seen it gone (at its next frame's
  // write, the server does not read from a stream), and the next client is streamed to.
  ::close(first.back());
  first.pop_back();
  for (int f = 0; f < 100 && server.connections() == 4; ++f) {
    server.publish(0, frame("frame one"));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(server.connections(), 3u);
  first.push_back(connect_to(server.port()));
  send_all(first.back(), get);
  ASSERT_TRUE(wait_for([&] { return server.clients() == 4; })) << server.clients();
  server.publish(0, frame("frame two"));
  for (const int fd : first)
    EXPECT_NE(receive(fd, 2000, part("frame two")).find(part("frame two")), std::string::npos);
  EXPECT_EQ(server.refused(), 3u);
  for (const int fd : first) ::close(fd);
}

// A client that does not send its request's header within request_timeout is closed — one
// silent, one sending a byte every 20 ms; a stream waiting longer for a frame is not.
TEST(CameraStream, AClientWithoutARequestIsClosedAfterTheRequestTimeout) {
  sim::MjpegLimits limits;
  limits.request_timeout = std::chrono::milliseconds(200);
  sim::MjpegServer server("127.0.0.1", 0, {"/left.mjpg"}, limits);
  {
    const auto t0 = std::chrono::steady_clock::now();
    const int fd = connect_to(server.port());
    bool closed = false;
    const std::string got = receive(fd, 2000, "", 1 << 20, &closed);
    const double took = seconds_since(t0);
    ::close(fd);
    EXPECT_TRUE(closed) << "a silent client was kept open";
    EXPECT_EQ(got, "");
    EXPECT_GE(took, 0.2);
    EXPECT_LT(took, 0.25);  // measured 0.2002 s … 0.2003 s
  }
  {
    const auto t0 = std::chrono::steady_clock::now();
    const int fd = connect_to(server.port());
    const std::string request =
        "GET /left.mjpg HTTP/1.1\r\nHost: 127.0.0.1\r\nUser-Agent: slow\r\n";
    bool closed = false;
    for (std::size_t k = 0; k < request.size() && !closed; ++k) {
      ::send(fd, &request[k], 1, MSG_NOSIGNAL);
      receive(fd, 20, "", 1 << 20, &closed);
    }
    if (!closed) receive(fd, 2000, "", 1 << 20, &closed);
    const double took = seconds_since(t0);
    ::close(fd);
    EXPECT_TRUE(closed) << "a client trickling its request was kept open";
    EXPECT_GE(took, 0.2);
    EXPECT_LT(took, 0.25);  // measured 0.2002 s … 0.2003 s
  }
  EXPECT_TRUE(wait_for([&] { return server.connections() == 0; }, 100));
  EXPECT_EQ(server.timed_out(), 2u);

  // A stream has no frame to be sent for twice the request timeout: it is not idle, and
  // is kept.
  const int fd = connect_to(server.port());
  send_all(fd, "GET /left.mjpg HTTP/1.1\r\n\r\n");
  ASSERT_TRUE(wait_for([&] { return server.clients() == 1; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  server.publish(0, frame("late frame"));
  EXPECT_NE(receive(fd, 2000, part("late frame")).find(part("late frame")), std::string::npos);
  EXPECT_EQ(server.timed_out(), 2u);
  ::close(fd);
}

// A stream whose client has stopped reading is closed once a write has been pending for
// write_timeout; a client of the other stream receives every frame meanwhile.
TEST(CameraStream, AStreamThatDoesNotDrainIsClosedAfterTheWriteTimeout) {
  sim::MjpegLimits limits;
  limits.write_timeout = std::chrono::milliseconds(300);
  sim::MjpegServer server("127.0.0.1", 0, {"/left.mjpg", "/right.mjpg"}, limits);
  const int stuck = connect_to(server.port());  // never reads
  send_all(stuck, "GET /left.mjpg HTTP/1.1\r\n\r\n");
  const int healthy = connect_to(server.port());
  send_all(healthy, "GET /right.mjpg HTTP/1.1\r\n\r\n");
  ASSERT_TRUE(wait_for([&] { return server.clients() == 2; }));
  constexpr int kFrames = 12;  // one each 50 ms on the right stream, for 0.6 s
  std::string healthy_got;
  std::thread reader(
      [&] { healthy_got = receive(healthy, 3000, part(fmt::format("right {}", kFrames - 1))); });
  // 16 MiB: more than the socket buffers hold (the sender's grows to tcp_wmem's 4 MiB at
  // most, the receiver's stays at tcp_rmem's 128 kiB while nothing is read), so the write to
  // the client that does not read cannot complete.
  const auto big = frame(std::string(16 << 20, 'j'));
  const auto t0 = std::chrono::steady_clock::now();
  server.publish(0, big);
  std::thread publisher([&] {
    for (int f = 0; f < kFrames; ++f) {
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(50 * f));
      server.publish(1, frame(fmt::format("right {}", f)));
    }
  });
  const bool closed = wait_for([&] { return server.clients() == 1; }, 3000);
  const double took = seconds_since(t0);
  publisher.join();
  reader.join();
  EXPECT_TRUE(closed) << "a client that does not read was kept";
  EXPECT_GE(took, 0.3);
  EXPECT_LT(took, 0.375);  // measured 0.300 s … 0.301 s
  EXPECT_EQ(server.timed_out(), 1u);
  EXPECT_EQ(server.clients(), 1u);
  for (int f = 0; f < kFrames; ++f)
    EXPECT_NE(healthy_got.find(part(fmt::format("right {}", f))), std::string::npos) << f;
  ::close(stuck);
  ::close(healthy);
}

namespace {

// Takes every descriptor the process may still open (with RLIMIT_NOFILE lowered to 1 024,
// as on most systems, so that this is quick), and gives them back when destroyed.
class ExhaustDescriptors {
 public:
  ExhaustDescriptors() {
    ::getrlimit(RLIMIT_NOFILE, &saved_);
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    EXPECT_GE(null, 0);
    rlimit low = saved_;
    low.rlim_cur = std::min<rlim_t>(saved_.rlim_cur, 1024);
    EXPECT_EQ(::setrlimit(RLIMIT_NOFILE, &low), 0);
    for (;;) {
      const int fd = ::fcntl(null, F_DUPFD_CLOEXEC, 0);
      if (fd < 0) {
        errno_ = errno;
        break;
      }
      fds_.push_back(fd);
    }
    fds_.push_back(null);
  }
  ~ExhaustDescriptors() { release(); }
  ExhaustDescriptors(const ExhaustDescriptors&) = delete;
  ExhaustDescriptors& operator=(const ExhaustDescriptors&) = delete;
  void release() {
    for (const int fd : fds_) ::close(fd);
    fds_.clear();
    ::setrlimit(RLIMIT_NOFILE, &saved_);
  }
  int error() const { return errno_; }  // why the last one could not be opened
  std::size_t taken() const { return fds_.size(); }

 private:
  rlimit saved_{};
  std::vector<int> fds_;
  int errno_ = 0;
};

}  // namespace

// With no descriptor left, the pending connection cannot be accepted: the server waits
// between its tries rather than retrying at once (which took a core's whole time and
// starved the streams), goes on streaming, and accepts the connection once descriptors are
// free again.
TEST(CameraStream, ExhaustedDescriptorsDoNotSpinTheAcceptLoop) {
  sim::MjpegServer server("127.0.0.1", 0, {"/left.mjpg"});
  const std::string get = "GET /left.mjpg HTTP/1.1\r\n\r\n";
  const int watching = connect_to(server.port());
  send_all(watching, get);
  ASSERT_TRUE(wait_for([&] { return server.clients() == 1; }));
  EXPECT_NE(receive(watching, 2000, "\r\n\r\n").find("200 OK"), std::string::npos);
  const int waiting = ::socket(AF_INET, SOCK_STREAM, 0);  // its descriptor taken beforehand
  ASSERT_GE(waiting, 0);
  double cpu = 0;
  std::uint64_t failed = 0;
  // The frames made before the descriptors are taken, so that nothing but the server needs
  // one then. (UndefinedBehaviorSanitizer's vptr check needs a pipe: this file and the
  // server's are built without it under the sanitizers; tests/CMakeLists.txt.)
  std::vector<sim::MjpegServer::Jpeg> starved;
  for (int f = 0; f < 10; ++f) starved.push_back(frame(fmt::format("starved {}", f)));
  {
    ExhaustDescriptors full;
    ASSERT_EQ(full.error(), EMFILE) << full.taken() << " descriptors taken";
    ASSERT_LT(::socket(AF_INET, SOCK_STREAM, 0), 0);
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_port = htons(server.port());
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    // The kernel completes the connection; the server's accept fails with EMFILE.
    ASSERT_EQ(::connect(waiting, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
    send_all(waiting, get);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::uint64_t failed_before = server.accept_failures();
    const double before = process_cpu_seconds();
    for (int f = 0; f < 10; ++f) {  // 10 frames a second meanwhile, for the stream open
      server.publish(0, starved[static_cast<std::size_t>(f)]);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    cpu = process_cpu_seconds() - before;
    failed = server.accept_failures() - failed_before;
    EXPECT_EQ(server.connections(), 1u);
  }
  // One try each accept_backoff (100 ms): 10 in the second, measured 10 (three runs);
  // retrying at once made 643 556 and took the io thread's whole second (1.004 s of CPU).
  EXPECT_GE(failed, 8u);
  EXPECT_LE(failed, 12u);
  RecordProperty("cpu_ms_without_descriptors", std::to_string(cpu * 1e3));
  std::printf("%llu accepts failed, %.1f ms of CPU in the second without descriptors\n",
              static_cast<unsigned long long>(failed), cpu * 1e3);
  // The stream went on: every frame reached its client.
  const std::string during = receive(watching, 2000, part("starved 9"));
  for (int f = 0; f < 10; ++f)
    EXPECT_NE(during.find(part(fmt::format("starved {}", f))), std::string::npos) << f;
  // With descriptors again, the waiting connection is accepted within the back-off (100 ms).
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_for([&] { return server.clients() == 2; }, 1000));
  const double took = seconds_since(t0);
  EXPECT_LT(took, 0.125);  // measured 0.050 s: the back-off half run when the test frees them
  server.publish(0, frame("with descriptors"));
  for (const int fd : {watching, waiting})
    EXPECT_NE(receive(fd, 2000, part("with descriptors")).find(part("with descriptors")),
              std::string::npos);
  ::close(watching);
  ::close(waiting);
}
