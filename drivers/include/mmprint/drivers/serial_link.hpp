// The bridge link on a real serial port (or a pseudo-terminal): Boost.Asio's serial_port,
// 8N1 at the configured baud rate, one I/O thread. The thread reads whatever arrives into the
// BridgeLink and, every millisecond, writes what the link has to send; the control loop only
// ever touches the BridgeLink (the Device seam), so it never waits on the port.
//
// A read or write error (the USB cable pulled, the board reset by its USB chip) closes the
// port, reports through the error callback, and reopens it every 250 ms until it is back; the
// link's session carries on over the gap (its retransmissions fill it).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "mmprint/drivers/bridge_link.hpp"

namespace mmprint::drivers {

struct SerialOptions {
  std::string path;               // /dev/ttyACM0, or the link `mmprint sim --pty-link` made
  unsigned baud = 115200;         // [bit/s]
  std::uint32_t reopen_ms = 250;  // [ms] between attempts after an error
  // The I/O runs on its own thread (true), or in the caller's calls of poll() (false: a
  // simulator stepping in lockstep with the control loop, without a thread hop per period).
  bool own_thread = true;
};

class SerialLink {
 public:
  using ErrorCallback = std::function<void(const std::string& message)>;

  // Opens the port and starts the I/O thread. Throws mmprint::DeviceError naming the port if
  // it cannot be opened or set up.
  SerialLink(const SerialOptions& options, BridgeLink& link, ErrorCallback on_error = {});
  ~SerialLink();  // stops the thread and closes the port
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;

  bool open() const { return open_.load(); }  // the port is open now
  // Without an own thread: runs the I/O that is ready now, then returns.
  void poll();
  std::uint64_t bytes_in() const { return in_.load(); }
  std::uint64_t bytes_out() const { return out_.load(); }
  std::uint32_t reopened() const { return reopened_.load(); }

 private:
  struct Io;
  std::unique_ptr<Io> io_;
  std::thread thread_;
  std::atomic<bool> open_{false};
  std::atomic<std::uint64_t> in_{0}, out_{0};
  std::atomic<std::uint32_t> reopened_{0};
};

// The host's steady clock in milliseconds (the link's time base), wrapping at 2^32.
std::uint32_t steady_ms();

}  // namespace mmprint::drivers
