#include "mmprint/core/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>

#include "mmprint/core/error.hpp"

namespace mmprint {

namespace {
// A file this long or longer is made durable chunk by chunk while it is written.
constexpr long long kChunk = 8LL << 20;
// The flusher may fall this many chunks behind before write() waits for it: a disk slower
// than the computation holds the writer back instead of filling the page cache.
constexpr long long kMaxBehind = 4;
}  // namespace

// fsync(2) costs in proportion to the data not yet on stable storage: on a virtual disk the
// final flush of its cache takes about 0.6 ms a MiB (54 ms for a 94-MB CSV), even when the
// pages were written back long before. The flusher is a thread that calls fdatasync(2) each
// time another chunk is written, so the disk works while the file is still being computed and
// commit()'s fsync waits for the last chunk only. It only waits on the disk (no computation);
// an error it meets is kept and reported by commit() (after a failed fdatasync the same
// descriptor's fsync would no longer report it).
class AtomicFile::Flusher {
 public:
  explicit Flusher(int fd) : fd_(fd), thread_([this] { run(); }) {}
  ~Flusher() { finish(); }

  // Stops the thread (after the fdatasync it may be in) and returns the first error it met.
  int finish() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    return error_;
  }

  // Asks for the first `bytes` of the file to be made durable; waits while the flusher is
  // more than kMaxBehind chunks behind.
  void request(long long bytes) {
    std::unique_lock lock(mutex_);
    requested_ = bytes;
    wake_.notify_all();
    done_.wait(lock, [&] { return requested_ - flushed_ <= kMaxBehind * kChunk || error_ != 0; });
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || requested_ > flushed_; });
      if (stop_) return;
      const long long target = requested_;
      lock.unlock();
      const int r = ::fdatasync(fd_);
      const int err = r == 0 ? 0 : errno;
      lock.lock();
      if (err != 0 && err != EINTR && error_ == 0) error_ = err;
      flushed_ = target;
      done_.notify_all();
    }
  }

  const int fd_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  long long requested_ = 0, flushed_ = 0;
  int error_ = 0;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(fmt::format("{}.tmp-{}", path_, ::getpid())) {
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw Error(
        fmt::format("{}: error: cannot create the output file: {}", path_, std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  flusher_.reset();  // before the descriptor it flushes is closed
  if (fd_ >= 0) {
    ::close(fd_);
    std::remove(temp_.c_str());
  }
}

void AtomicFile::write(std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw Error(fmt::format("{}: error: write failed: {}", path_,
                              std::strerror(n < 0 ? errno : ENOSPC)));
    p += n;
    left -= static_cast<std::size_t>(n);
    written_ += n;
  }
  if (written_ - handed_ >= kChunk) {
    if (!flusher_) flusher_ = std::make_unique<Flusher>(fd_);
    flusher_->request(written_);
    handed_ = written_;
  }
}

void AtomicFile::commit() {
  const int flush_err = flusher_ ? flusher_->finish() : 0;
  flusher_.reset();
  const bool ok = flush_err == 0 && ::fsync(fd_) == 0;
  const int err = flush_err != 0 ? flush_err : errno;
  const bool closed = ::close(fd_) == 0;
  const int close_err = errno;
  fd_ = -1;
  if (!ok || !closed || std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int e = !ok ? err : !closed ? close_err : errno;
    std::remove(temp_.c_str());
    throw Error(
        fmt::format("{}: error: cannot write the output file: {}", path_, std::strerror(e)));
  }
}

}  // namespace mmprint
