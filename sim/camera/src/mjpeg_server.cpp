#include "mmprint/sim_camera/mjpeg_server.hpp"

#include <fmt/format.h>

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/streambuf.hpp>
#include <boost/asio/write.hpp>
#include <istream>
#include <list>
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
  Session(MjpegServer& server, tcp::socket s) : owner(server), socket(std::move(s)) {}
  MjpegServer& owner;
  tcp::socket socket;
  asio::streambuf request{kMaxRequest};
  std::size_t stream = 0;
  bool streaming = false, writing = false, counted = false;
  std::string header;
  Jpeg sending, pending;
};

struct MjpegServer::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::string address;
  std::vector<std::string> paths;
  std::uint16_t port = 0;
  // The clients being streamed to (a request or a page in flight is held by its handler).
  std::list<std::shared_ptr<Session>> sessions;  // the io thread's alone
  std::thread thread;
};

namespace {

std::string page(const std::vector<std::string>& paths) {
  std::string imgs;
  for (const std::string& p : paths)
    imgs += fmt::format("<figure><img src=\"{0}\" alt=\"{0}\"><figcaption>{0}</figcaption></figure>",
                        p);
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
    s.impl_->acceptor.async_accept([&s](boost::system::error_code e, tcp::socket sock) {
      if (e == asio::error::operation_aborted) return;
      if (!e) {
        read_request(std::make_shared<Session>(s, std::move(sock)));
      }
      accept(s);
    });
  }
  static void read_request(const std::shared_ptr<Session>& c) {
    asio::async_read_until(
        c->socket, c->request, "\r\n\r\n",
        [c](boost::system::error_code e, std::size_t) {
          if (e) return;  // gone, or a request over kMaxRequest: the socket closes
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
    asio::async_write(c->socket, asio::buffer(c->header),
                      [c](boost::system::error_code e, std::size_t) {
                        c->writing = false;
                        if (e || !c->streaming) {
                          boost::system::error_code ignored;
                          c->socket.shutdown(tcp::socket::shutdown_both, ignored);
                          return;
                        }
                        c->counted = true;
                        ++c->owner.clients_;
                        c->owner.impl_->sessions.push_back(c);  // held while streamed to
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
    asio::async_write(c->socket, parts, [c](boost::system::error_code e, std::size_t) {
      c->writing = false;
      c->sending.reset();
      if (e) {  // the client went away: forget it
        if (c->counted) --c->owner.clients_;
        c->counted = false;
        c->streaming = false;
        c->owner.impl_->sessions.remove(c);
        return;
      }
      ++c->owner.served_;
      if (c->pending) write_frame(c);
    });
  }
};

MjpegServer::MjpegServer(const std::string& address, std::uint16_t port,
                         std::vector<std::string> paths)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.address = address;
  m.paths = std::move(paths);
  boost::system::error_code ec;
  const auto ip = asio::ip::make_address(address, ec);
  if (ec) throw DeviceError(address, fmt::format("not an IP address: {}", ec.message()));
  const tcp::endpoint at(ip, port);
  const std::string where = fmt::format("{}:{}", address, port);
  m.acceptor.open(at.protocol(), ec);
  if (!ec) m.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(at, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw DeviceError(where, fmt::format("cannot listen for the cameras' streams: {}", ec.message()));
  m.port = m.acceptor.local_endpoint().port();

  Io::accept(*this);
  m.thread = std::thread([&m] { m.io.run(); });
}

MjpegServer::~MjpegServer() {
  Impl& m = *impl_;
  asio::post(m.io, [&m] {
    boost::system::error_code ignored;
    m.acceptor.close(ignored);
    for (const auto& c : m.sessions) c->socket.close(ignored);
    m.sessions.clear();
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
      if (!c->writing && c->counted) Io::write_frame(c);
    }
  });
}

}  // namespace mmprint::sim
