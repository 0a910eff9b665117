// A Motion-JPEG server over HTTP (Boost.Asio): each stream is a path (e.g. /left.mjpg) whose
// response is `multipart/x-mixed-replace`, one JPEG part per published frame — what IP cameras
// and mjpg-streamer serve, and what cv::VideoCapture opens through FFmpeg (its mpjpeg demuxer)
// and a browser shows. "/" is a page showing every stream.
//
// One thread runs the sockets. A slow client is not waited for: it gets the newest frame
// when its last one is written, never a backlog (a camera delivers the present or nothing).
//
// Its resources are bounded (MjpegLimits): at most max_clients connections at once, the one
// over them answered 503 and closed at once; a client that has not sent its request's header
// within request_timeout, or whose socket has not taken a write within write_timeout, is
// closed; and when accept fails (the process out of descriptors: EMFILE, ENFILE) the server
// waits accept_backoff before it tries again instead of spinning on the pending connection.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mmprint::sim {

struct MjpegLimits {
  // Connections open at once, whatever their state: a browser showing the page holds two,
  // `mmprint print --port` two, so 32 leave room for a dozen viewers while the server takes
  // at most 32 of the process's descriptors (1 024 under the usual limit).
  std::size_t max_clients = 32;
  // From the accept to the request's header complete: a client on the loopback or a LAN
  // sends it in a millisecond; 5 s allows a slow link and a person typing into telnet.
  std::chrono::milliseconds request_timeout{5000};
  // One write (a frame, or the page) pending this long: the client has stopped reading, and
  // holding its socket would only keep its descriptor and the kernel's buffers taken.
  std::chrono::milliseconds write_timeout{10000};
  // After a failed accept, before the next: 100 ms costs a connection at most that much
  // delay and keeps the io thread's load from a full descriptor table at ten calls a second.
  std::chrono::milliseconds accept_backoff{100};
};

class MjpegServer {
 public:
  using Jpeg = std::shared_ptr<const std::vector<std::uint8_t>>;

  // Listens on address:port (port 0: any free one, see port()) with one stream a path, each
  // beginning with '/'. Throws DeviceError naming address:port when it cannot listen there,
  // and std::invalid_argument when a limit is not positive.
  MjpegServer(const std::string& address, std::uint16_t port, std::vector<std::string> paths,
              MjpegLimits limits = {});
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  std::uint16_t port() const;
  std::string url(std::size_t stream) const;  // http://address:port/path
  // Sends `jpeg` as the next frame of a stream to each of its clients. Any thread.
  void publish(std::size_t stream, Jpeg jpeg);
  std::size_t clients() const { return clients_.load(); }          // watching now, all streams
  std::uint64_t served() const { return served_.load(); }          // frames written, all clients
  std::size_t connections() const { return connections_.load(); }  // open now, in any state
  std::uint64_t refused() const { return refused_.load(); }        // answered 503: over max_clients
  std::uint64_t timed_out() const { return timed_out_.load(); }    // closed by either timeout
  std::uint64_t accept_failures() const { return accept_failures_.load(); }  // EMFILE and kin

 private:
  struct Impl;
  struct Session;
  struct Io;  // the handlers, on the io thread
  std::unique_ptr<Impl> impl_;
  std::atomic<std::size_t> clients_{0};
  std::atomic<std::uint64_t> served_{0};
  std::atomic<std::size_t> connections_{0};
  std::atomic<std::uint64_t> refused_{0}, timed_out_{0}, accept_failures_{0};
};

}  // namespace mmprint::sim
