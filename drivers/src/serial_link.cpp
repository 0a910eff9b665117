#include "mmprint/drivers/serial_link.hpp"

#include <fmt/format.h>

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <chrono>

#include "mmprint/core/error.hpp"

namespace mmprint::drivers {

namespace asio = boost::asio;

std::uint32_t steady_ms() {
  using namespace std::chrono;
  return static_cast<std::uint32_t>(
      duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count());
}

// Everything the I/O thread owns. Handlers run only on that thread.
struct SerialLink::Io {
  SerialOptions options;
  BridgeLink& link;
  ErrorCallback on_error;
  SerialLink& owner;
  asio::io_context context;
  asio::serial_port port{context};
  asio::steady_timer tick{context}, reopen{context};
  std::array<std::uint8_t, 512> rx{};
  std::array<std::uint8_t, 4 * protocol::kMaxFrame> tx{};
  std::size_t tx_used = 0;
  bool writing = false, stopping = false;

  Io(const SerialOptions& o, BridgeLink& l, ErrorCallback e, SerialLink& s)
      : options(o), link(l), on_error(std::move(e)), owner(s) {}

  // Opens and sets up the port; the error in words, or "" when it is open.
  std::string open_port() {
    boost::system::error_code ec;
    port.open(options.path, ec);
    if (ec)
      return fmt::format("cannot open the port: {}{}", ec.message(),
                         ec == boost::system::errc::inappropriate_io_control_operation
                             ? " (is it a serial port?)"
                             : "");
    using sp = asio::serial_port_base;
    port.set_option(sp::baud_rate(options.baud), ec);
    if (!ec) port.set_option(sp::character_size(8), ec);
    if (!ec) port.set_option(sp::parity(sp::parity::none), ec);
    if (!ec) port.set_option(sp::stop_bits(sp::stop_bits::one), ec);
    if (!ec) port.set_option(sp::flow_control(sp::flow_control::none), ec);
    if (ec) {
      port.close(ec);
      return fmt::format("cannot set {} baud 8N1 on the port: {}", options.baud, ec.message());
    }
    owner.open_ = true;
    return {};
  }

  void fail(const std::string& what, const boost::system::error_code& ec) {
    if (stopping) return;
    if (owner.open_) {
      boost::system::error_code ignored;
      port.close(ignored);
      owner.open_ = false;
      writing = false;
      tx_used = 0;
      if (on_error)
        on_error(fmt::format("{}: {}: {}; reopening", options.path, what, ec.message()));
    }
    reopen.expires_after(std::chrono::milliseconds(options.reopen_ms));
    reopen.async_wait([this](const boost::system::error_code& e) {
      if (e || stopping) return;
      if (open_port().empty()) {
        ++owner.reopened_;
        link.reconnect(steady_ms());
        if (on_error) on_error(fmt::format("{}: reopened", options.path));
        read();
      } else {
        fail("still closed", {});
      }
    });
  }

  void read() {
    port.async_read_some(asio::buffer(rx),
                         [this](const boost::system::error_code& ec, std::size_t n) {
                           if (ec) {
                             if (ec != asio::error::operation_aborted) fail("read failed", ec);
                             return;
                           }
                           owner.in_ += n;
                           link.on_bytes(rx.data(), n, steady_ms());
                           read();
                         });
  }

  // Every millisecond: what the link has to send, one write at a time.
  void schedule() {
    tick.expires_after(std::chrono::milliseconds(1));
    tick.async_wait([this](const boost::system::error_code& ec) {
      if (ec || stopping) return;
      pump();
      schedule();
    });
  }

  void pump() {
    if (!owner.open_ || writing) return;
    tx_used = link.output(tx.data(), tx.size(), steady_ms());
    if (tx_used == 0) return;
    writing = true;
    asio::async_write(port, asio::buffer(tx.data(), tx_used),
                      [this](const boost::system::error_code& ec, std::size_t n) {
                        writing = false;
                        if (ec) {
                          if (ec != asio::error::operation_aborted) fail("write failed", ec);
                          return;
                        }
                        owner.out_ += n;
                        pump();  // more may be due already
                      });
  }
};

SerialLink::SerialLink(const SerialOptions& options, BridgeLink& link, ErrorCallback on_error)
    : io_(std::make_unique<Io>(options, link, std::move(on_error), *this)) {
  const std::string error = io_->open_port();
  if (!error.empty()) throw DeviceError(options.path, error);
  link.reconnect(steady_ms());
  // What the control loop queues goes out at once, not at the next millisecond's tick.
  link.set_wake([this] { asio::post(io_->context, [this] { io_->pump(); }); });
  io_->read();
  io_->schedule();
  if (options.own_thread) thread_ = std::thread([this] { io_->context.run(); });
}

void SerialLink::poll() {
  if (thread_.joinable()) return;  // the own thread does it
  io_->context.poll();
}

SerialLink::~SerialLink() {
  io_->link.set_wake({});
  asio::post(io_->context, [this] {
    io_->stopping = true;
    boost::system::error_code ignored;
    io_->tick.cancel();
    io_->reopen.cancel();
    io_->port.close(ignored);
  });
  if (thread_.joinable()) {
    thread_.join();
  } else {
    io_->context.run();  // the close, and the handlers it cancels
  }
}

}  // namespace mmprint::drivers
