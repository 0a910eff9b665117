// The pseudo-terminal of `mmprint sim --pty-link` and of `print --sim`: POSIX's posix_openpt,
// raw mode, the master non-blocking.
#pragma once

#include <errno.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "mmprint/core/error.hpp"

namespace mmprint::sim {

// A pseudo-terminal whose slave side is reachable at `link` (a symbolic link; none if empty),
// removed again when done. The slave stays open here too, so that the host may close and
// reopen it. The master side is the simulated bridge's end of the line.
class Pty {
 public:
  explicit Pty(const std::string& link) : link_(link) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
      throw DeviceError(link,
                        fmt::format("cannot make a pseudo-terminal: {}", std::strerror(errno)));
    const char* name = ::ptsname(master_);
    if (!name) throw DeviceError(link, "cannot name the pseudo-terminal");
    slave_name_ = name;
    slave_ = ::open(name, O_RDWR | O_NOCTTY);
    if (slave_ < 0)
      throw DeviceError(link, fmt::format("cannot open {}: {}", slave_name_, std::strerror(errno)));
    termios t{};
    ::tcgetattr(slave_, &t);
    ::cfmakeraw(&t);
    ::cfsetispeed(&t, B115200);
    ::cfsetospeed(&t, B115200);
    ::tcsetattr(slave_, TCSANOW, &t);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    if (link.empty()) return;
    struct stat st {};
    if (::lstat(link.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode))
        throw DeviceError(link, "exists and is not a symbolic link: not replaced");
      // A link to a terminal that still exists is another simulator's (a pty's slave goes
      // away with its master): taking it over would cut that one's host off, and deleting it
      // on exit would leave that one unreachable. A stale link is replaced.
      struct stat target {};
      if (::stat(link.c_str(), &target) == 0 && S_ISCHR(target.st_mode))
        throw DeviceError(link,
                          fmt::format("is in use: it links to {}, a terminal that is open (another "
                                      "mmprint sim?); stop that one (or remove the link if none "
                                      "runs), or name another link",
                                      read_link(link)));
      ::unlink(link.c_str());
    }
    if (::symlink(name, link.c_str()) != 0)
      throw DeviceError(
          link, fmt::format("cannot make the link to {}: {}", slave_name_, std::strerror(errno)));
    linked_ = true;
  }
  ~Pty() {
    if (linked_ && read_link(link_) == slave_name_) ::unlink(link_.c_str());  // ours still
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  // What the host wrote (nothing if nothing came).
  std::size_t read(std::uint8_t* out, std::size_t room) {
    const ssize_t n = ::read(master_, out, room);
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  // Writes what it can now; the rest stays queued (a host that does not read fills the pty).
  void write(const std::vector<std::uint8_t>& bytes) {
    pending_.insert(pending_.end(), bytes.begin(), bytes.end());
    while (!pending_.empty()) {
      const ssize_t n = ::write(master_, pending_.data(), pending_.size());
      if (n <= 0) break;
      pending_.erase(pending_.begin(), pending_.begin() + n);
    }
    if (pending_.size() > 4096) pending_.erase(pending_.begin(), pending_.end() - 4096);
  }
  const std::string& slave_name() const { return slave_name_; }

 private:
  static std::string read_link(const std::string& path) {
    char target[4096];
    const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
    return n > 0 ? std::string(target, static_cast<std::size_t>(n)) : std::string();
  }

  std::string link_, slave_name_;
  int master_ = -1, slave_ = -1;
  bool linked_ = false;
  std::vector<std::uint8_t> pending_;
};

}  // namespace mmprint::sim
