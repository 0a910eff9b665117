#include "mmprint/host/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "mmprint/core/error.hpp"

namespace mmprint::host {

namespace {
// Written-back in chunks as the file grows (Linux): the disk works while the CSV is still
// being computed, and commit()'s fsync waits only for the last chunk instead of the whole file.
// The chunk before the last must be on its way before a new one starts, which also bounds the
// dirty page cache a long run leaves behind to about two chunks.
constexpr off_t kWritebackChunk = off_t{8} << 20;
}  // namespace

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(fmt::format("{}.tmp-{}", path_, ::getpid())) {
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw Error(
        fmt::format("{}: error: cannot create the output file: {}", path_, std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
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
#ifdef __linux__
  // Start writing back each finished chunk (asynchronous), and wait for the one before it.
  // Advisory only: an error here shows again at fsync().
  while (written_ - started_ >= kWritebackChunk) {
    ::sync_file_range(fd_, started_, kWritebackChunk, SYNC_FILE_RANGE_WRITE);
    if (started_ >= kWritebackChunk)
      ::sync_file_range(fd_, started_ - kWritebackChunk, kWritebackChunk,
                        SYNC_FILE_RANGE_WAIT_BEFORE | SYNC_FILE_RANGE_WRITE |
                            SYNC_FILE_RANGE_WAIT_AFTER);
    started_ += kWritebackChunk;
  }
#endif
}

void AtomicFile::commit() {
  const bool ok = ::fsync(fd_) == 0;
  const int err = errno;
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

}  // namespace mmprint::host
