// A Motion-JPEG server over HTTP (Boost.Asio): each stream is a path (e.g. /left.mjpg) whose
// response is `multipart/x-mixed-replace`, one JPEG part per published frame — what IP cameras
// and mjpg-streamer serve, and what cv::VideoCapture opens through FFmpeg (its mpjpeg demuxer)
// and a browser shows. "/" is a page showing every stream.
//
// One thread runs the sockets. A slow client is not waited for: it gets the newest frame
// when its last one is written, never a backlog (a camera delivers the present or nothing).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mmprint::sim {

class MjpegServer {
 public:
  using Jpeg = std::shared_ptr<const std::vector<std::uint8_t>>;

  // Listens on address:port (port 0: any free one, see port()) with one stream a path, each
  // beginning with '/'. Throws DeviceError naming address:port when it cannot listen there.
  MjpegServer(const std::string& address, std::uint16_t port, std::vector<std::string> paths);
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  std::uint16_t port() const;
  std::string url(std::size_t stream) const;  // http://address:port/path
  // Sends `jpeg` as the next frame of a stream to each of its clients. Any thread.
  void publish(std::size_t stream, Jpeg jpeg);
  std::size_t clients() const { return clients_.load(); }  // watching now, all streams
  std::uint64_t served() const { return served_.load(); }  // frames written, all clients

 private:
  struct Impl;
  struct Session;
  struct Io;  // the handlers, on the io thread
  std::unique_ptr<Impl> impl_;
  std::atomic<std::size_t> clients_{0};
  std::atomic<std::uint64_t> served_{0};
};

}  // namespace mmprint::sim
