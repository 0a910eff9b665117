#include "mmprint/core/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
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

// What a file that is not a regular one is, for the message refusing to replace it.
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISLNK(mode)) return "a symbolic link (name the file it points to)";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The process's umask, read without changing it (umask(2) would, for every thread at once).
mode_t current_umask() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "Umask:") {
      unsigned mask = 0;
      status >> std::oct >> mask;
      return static_cast<mode_t>(mask & 0777);
    }
    status.ignore(1 << 16, '\n');
  }
  return 022;
}

// Refuses a target that exists and is not a regular file, or that is one of `inputs`.
void check_target(const std::string& path, const std::vector<std::string>& inputs) {
  struct stat target {};
  if (::lstat(path.c_str(), &target) != 0) return;  // a new file (or one we cannot see: open says)
  if (!S_ISREG(target.st_mode))
    throw Error(fmt::format("{}: error: the output is {}; it would be replaced by a file", path,
                            kind_of(target.st_mode)));
  for (const std::string& input : inputs) {
    struct stat in {};
    if (input.empty() || input == "-" || ::stat(input.c_str(), &in) != 0) continue;
    if (in.st_dev == target.st_dev && in.st_ino == target.st_ino)
      throw Error(fmt::format(
          "{}: error: the output is this run's input {}: writing it would destroy what is read; "
          "name another output",
          path, input));
  }
}

// The temporary file's pattern for mkstemp: hidden beside the target, in the same folder so
// that the rename stays on one file system.
std::string temp_pattern(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  return fmt::format("{}.{}.tmp-XXXXXX", dir, base);
}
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

AtomicFile::AtomicFile(std::string path, const std::vector<std::string>& inputs)
    : path_(std::move(path)), temp_(temp_pattern(path_)) {
  if (path_.empty() || path_.back() == '/')
    throw Error(fmt::format("{}: error: the output names a folder, not a file", path_));
  check_target(path_, inputs);
  fd_ = ::mkostemp(temp_.data(), O_CLOEXEC);  // O_CREAT | O_EXCL, mode 0600
  if (fd_ < 0)
    throw Error(
        fmt::format("{}: error: cannot create the output file: {}", path_, std::strerror(errno)));
  // The finished file gets the mode a plain creation would give it (0666 less the umask).
  if (::fchmod(fd_, 0666 & ~current_umask()) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    std::remove(temp_.c_str());
    throw Error(
        fmt::format("{}: error: cannot create the output file: {}", path_, std::strerror(e)));
  }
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
      throw Error(
          fmt::format("{}: error: write failed: {}", path_, std::strerror(n < 0 ? errno : ENOSPC)));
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
  // Checked again at the end: what the target became while the run wrote (a link or a FIFO
  // made in its place) is refused too, and the temporary file removed.
  try {
    check_target(path_, {});
  } catch (...) {
    std::remove(temp_.c_str());
    throw;
  }
  if (!ok || !closed || std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int e = !ok ? err : !closed ? close_err : errno;
    std::remove(temp_.c_str());
    throw Error(
        fmt::format("{}: error: cannot write the output file: {}", path_, std::strerror(e)));
  }
}

}  // namespace mmprint
