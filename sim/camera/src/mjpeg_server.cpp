#include "mmprint/sim_camera/mjpeg_server.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/streambuf.hpp>
#include <boost/asio/write.hpp>
#include <istream>
#include <list>
#include <stdexcept>
#include <thread>

#include "mmprint/core/error.hpp"

namespace mmprint::sim {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {
constexpr const char* kBoundary = "mmprintframe";
constexpr std::size_t kMaxRequest = 8192;  // a request's line and headers
}  // namespace

struct MjpegServer::Session {
  Session(MjpegServer& server, tcp::socket s)
      : owner(server), socket(std::move(s)), timer(socket.get_executor()) {}
  MjpegServer& owner;
  tcp::socket socket;
  asio::steady_timer timer;  // the request's deadline, then each write's
  std::uint64_t armed = 0;   // counts the deadlines set: one that fires late is not acted on
  std::list<std::shared_ptr<Session>>::iterator at;  // in Impl::sessions while open
  asio::streambuf request{kMaxRequest};
  std::size_t stream = 0;
  bool open = true, streaming = false, watching = false, writing = false;
  std::string header;
  Jpeg sending, pending;
};

struct MjpegServer::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  asio::steady_timer backoff{io};  // between a failed accept and the next
  MjpegLimits limits;
  std::string address;
  std::vector<std::string> paths;
  std::uint16_t port = 0;
  std::string busy;  // the 503 answer
  // Every connection open, in any state; the io thread's alone. A connection's handlers
  // hold it too, and it is destroyed once it is closed here and the last of them has run.
  std::list<std::shared_ptr<Session>> sessions;
  bool stopping = false;  // the destructor's: nothing is started any more
  std::thread thread;
};

namespace {

std::string page(const std::vector<std::string>& paths) {
  std::string imgs;
  for (const std::string& p : paths)
    imgs += fmt::format(
        "<figure><img src=\"{0}\" alt=\"{0}\"><figcaption>{0}</figcaption></figure>", p);
  return fmt::format(
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>mmprint sim: the "
      "cameras</title><style>body{{font-family:sans-serif;background:#222;color:#ddd}}"
      "figure{{display:inline-block;margin:8px}}</style></head><body><h1>mmprint sim: the "
      "platform's cameras</h1>{}</body></html>",
      imgs);
}

}  // namespace

// Accept, read the request, answer: one chain of handlers a client, all on the io thread.
struct MjpegServer::Io {
  static void accept(MjpegServer& s) {
    if (s.impl_->stopping) return;
    s.impl_->acceptor.async_accept([&s](boost::system::error_code e, tcp::socket sock) {
      Impl& m = *s.impl_;
      if (m.stopping || e == asio::error::operation_aborted) return;
      if (e) {
        // EMFILE or ENFILE (no descriptor left), ENOBUFS, ENOMEM: the connection stays in
        // the listen queue and the acceptor stays readable, so accepting again at once would
        // fail again at once, for as long as the shortage lasts, at 100 % of a core.
        ++s.accept_failures_;
        m.backoff.expires_after(m.limits.accept_backoff);
        m.backoff.async_wait([&s](boost::system::error_code waited) {
          if (!waited) accept(s);
        });
        return;
      }
      if (m.sessions.size() >= m.limits.max_clients) {
        refuse(s, std::move(sock));
      } else {
        auto c = std::make_shared<Session>(s, std::move(sock));
        m.sessions.push_front(c);
        c->at = m.sessions.begin();
        ++s.connections_;
        arm(c, m.limits.request_timeout);
        read_request(c);
      }
      accept(s);
    });
  }
  // Over max_clients: answered 503 and closed at once, never held open.
  static void refuse(MjpegServer& s, tcp::socket sock) {
    boost::system::error_code ignored;
    sock.non_blocking(true, ignored);
    // The request received so far is read and dropped: closing a socket with bytes unread
    // resets the connection, which may destroy the answer before the client reads it.
    std::array<char, kMaxRequest> sink;
    sock.read_some(asio::buffer(sink), ignored);
    // A new socket's send buffer is empty: the answer (under 200 bytes) fits in one write.
    sock.write_some(asio::buffer(s.impl_->busy), ignored);
    sock.shutdown(tcp::socket::shutdown_both, ignored);
    sock.close(ignored);
    ++s.refused_;
  }
  // Closes the connection `after` from now unless disarmed or re-armed before.
  static void arm(const std::shared_ptr<Session>& c, std::chrono::milliseconds after) {
    const std::uint64_t n = ++c->armed;
    c->timer.expires_after(after);
    c->timer.async_wait([c, n](boost::system::error_code e) {
      if (e || !c->open || c->armed != n) return;
      ++c->owner.timed_out_;
      close(c);
    });
  }
  static void disarm(const std::shared_ptr<Session>& c) {
    ++c->armed;
    c->timer.cancel();
  }
  static void close(const std::shared_ptr<Session>& c) {
    if (!c->open) return;
    c->open = false;
    disarm(c);
    boost::system::error_code ignored;
    c->socket.shutdown(tcp::socket::shutdown_both, ignored);
    c->socket.close(ignored);  // the handlers pending are called with operation_aborted
    if (c->watching) --c->owner.clients_;
    c->watching = false;
    --c->owner.connections_;
    c->owner.impl_->sessions.erase(c->at);
  }
  static void read_request(const std::shared_ptr<Session>& c) {
    asio::async_read_until(c->socket, c->request, "\r\n\r\n",
                           [c](boost::system::error_code e, std::size_t) {
                             if (!c->open) return;
                             if (e) {  // gone, or a request over kMaxRequest
                               close(c);
                               return;
                             }
                             disarm(c);
                             std::istream in(&c->request);
                             std::string method, target;
                             in >> method >> target;
                             const auto q = target.find('?');
                             if (q != std::string::npos) target.resize(q);
                             answer(c, method, target);
                           });
  }
  static void answer(const std::shared_ptr<Session>& c, const std::string& method,
                     const std::string& target) {
    Impl& m = *c->owner.impl_;
    std::string reply;
    if (method != "GET") {
      reply = "HTTP/1.0 405 Method Not Allowed\r\nAllow: GET\r\nConnection: close\r\n\r\n";
    } else if (target == "/" || target == "/index.html") {
      const std::string body = page(m.paths);
      reply = fmt::format(
          "HTTP/1.0 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: "
          "{}\r\nConnection: close\r\n\r\n{}",
          body.size(), body);
    } else {
      for (std::size_t k = 0; k < m.paths.size(); ++k)
        if (target == m.paths[k]) {
          c->stream = k;
          c->streaming = true;
        }
      if (c->streaming) {
        reply = fmt::format(
            "HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary={}\r\n"
            "Cache-Control: no-cache, no-store\r\nPragma: no-cache\r\nConnection: "
            "close\r\n\r\n",
            kBoundary);
      } else {
        const std::string body = fmt::format("no stream at {}\r\n", target);
        reply = fmt::format(
            "HTTP/1.0 404 Not Found\r\nContent-Type: text/plain\r\nContent-Length: "
            "{}\r\nConnection: close\r\n\r\n{}",
            body.size(), body);
      }
    }
    c->header = std::move(reply);
    c->writing = true;
    arm(c, m.limits.write_timeout);
    asio::async_write(c->socket, asio::buffer(c->header),
                      [c](boost::system::error_code e, std::size_t) {
                        c->writing = false;
                        if (!c->open) return;
                        disarm(c);
                        if (e || !c->streaming) {
                          close(c);
                          return;
                        }
                        c->watching = true;
                        ++c->owner.clients_;
                        if (c->pending) write_frame(c);
                      });
  }
  static void write_frame(const std::shared_ptr<Session>& c) {
    c->sending = std::move(c->pending);
    c->pending.reset();
    c->header = fmt::format("--{}\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\n\r\n",
                            kBoundary, c->sending->size());
    static constexpr char kEnd[] = "\r\n";
    const std::array<asio::const_buffer, 3> parts = {
        asio::buffer(c->header), asio::buffer(*c->sending), asio::buffer(kEnd, 2)};
    c->writing = true;
    arm(c, c->owner.impl_->limits.write_timeout);
    asio::async_write(c->socket, parts, [c](boost::system::error_code e, std::size_t) {
      c->writing = false;
      c->sending.reset();
      if (!c->open) return;
      disarm(c);
      if (e) {  // the client went away: forget it
        close(c);
        return;
      }
      ++c->owner.served_;
      if (c->pending) write_frame(c);
    });
  }
};

MjpegServer::MjpegServer(const std::string& address, std::uint16_t port,
                         std::vector<std::string> paths, MjpegLimits limits)
    : impl_(std::make_unique<Impl>()) {
  if (limits.max_clients == 0) throw std::invalid_argument("MjpegLimits: max_clients is 0");
  if (limits.request_timeout.count() <= 0 || limits.write_timeout.count() <= 0 ||
      limits.accept_backoff.count() <= 0)
    throw std::invalid_argument("MjpegLimits: a time that is not positive");
  Impl& m = *impl_;
  m.limits = limits;
  m.address = address;
  m.paths = std::move(paths);
  // A client turned away may try again once a silent one has been timed out.
  const auto retry =
      std::max<std::chrono::milliseconds::rep>(1, (limits.request_timeout.count() + 999) / 1000);
  const std::string busy =
      fmt::format("the camera server has {} clients already\r\n", limits.max_clients);
  m.busy = fmt::format(
      "HTTP/1.0 503 Service Unavailable\r\nRetry-After: {}\r\nContent-Type: "
      "text/plain\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{}",
      retry, busy.size(), busy);
  boost::system::error_code ec;
  const auto ip = asio::ip::make_address(address, ec);
  if (ec) throw DeviceError(address, fmt::format("not an IP address: {}", ec.message()));
  const tcp::endpoint at(ip, port);
  const std::string where = fmt::format("{}:{}", address, port);
  m.acceptor.open(at.protocol(), ec);
  if (!ec) m.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(at, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw DeviceError(where,
                      fmt::format("cannot listen for the cameras' streams: {}", ec.message()));
  m.port = m.acceptor.local_endpoint().port();

  Io::accept(*this);
  m.thread = std::thread([&m] { m.io.run(); });
}

MjpegServer::~MjpegServer() {
  Impl& m = *impl_;
  asio::post(m.io, [&m] {
    m.stopping = true;
    boost::system::error_code ignored;
    m.acceptor.close(ignored);
    m.backoff.cancel();
    while (!m.sessions.empty()) {
      const std::shared_ptr<Session> c = m.sessions.front();
      Io::close(c);
    }
  });
  m.thread.join();
}

std::uint16_t MjpegServer::port() const { return impl_->port; }

std::string MjpegServer::url(std::size_t stream) const {
  return fmt::format("http://{}:{}{}", impl_->address, port(), impl_->paths.at(stream));
}

void MjpegServer::publish(std::size_t stream, Jpeg jpeg) {
  asio::post(impl_->io, [this, stream, jpeg = std::move(jpeg)] {
    for (const std::shared_ptr<Session>& c : impl_->sessions) {
      if (!c->streaming || c->stream != stream) continue;
      c->pending = jpeg;  // replaces one not yet sent: the newest frame only
      if (!c->writing && c->watching) Io::write_frame(c);
    }
  });
}

}  // namespace mmprint::sim
