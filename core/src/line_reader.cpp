#include "mmprint/core/line_reader.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mmprint/core/error.hpp"
#include "mmprint/core/stop.hpp"

namespace mmprint {

namespace {

class FdSource final : public ByteSource {
 public:
  FdSource(int fd, bool owned, std::string name) : fd_(fd), owned_(owned), name_(std::move(name)) {
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode))
      size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~FdSource() override {
    if (owned_) ::close(fd_);
  }
  FdSource(const FdSource&) = delete;
  FdSource& operator=(const FdSource&) = delete;

  std::size_t read(char* buffer, std::size_t capacity) override {
    for (;;) {
      const ssize_t n = ::read(fd_, buffer, capacity);
      if (n >= 0) return static_cast<std::size_t>(n);
      if (errno == EINTR) {
        if (stop_requested()) throw Stopped{};  // a signal woke a read that may never return
        continue;
      }
      throw Error(fmt::format("{}: error: read failed: {}", name_, std::strerror(errno)));
    }
  }
  std::optional<std::uint64_t> size() const override { return size_; }

 private:
  int fd_;
  bool owned_;
  std::string name_;
  std::optional<std::uint64_t> size_;
};

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  std::size_t read(char* buffer, std::size_t capacity) override {
    const std::size_t n = std::min(capacity, bytes_.size() - pos_);
    std::memcpy(buffer, bytes_.data() + pos_, n);
    pos_ += n;
    return n;
  }
  std::optional<std::uint64_t> size() const override { return bytes_.size(); }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

std::unique_ptr<ByteSource> open_source(const std::string& path) {
  if (path == "-") return std::make_unique<FdSource>(STDIN_FILENO, false, "<stdin>");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError({path, 0, 0}, fmt::format("cannot open: {}", std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError({path, 0, 0}, "is a directory, not a G-code file");
  }
#ifdef POSIX_FADV_SEQUENTIAL
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
  return std::make_unique<FdSource>(fd, true, path);
}

std::unique_ptr<ByteSource> memory_source(std::string_view bytes) {
  return std::make_unique<MemorySource>(bytes);
}

LineReader::LineReader(std::unique_ptr<ByteSource> source, std::string name)
    : source_(std::move(source)), name_(std::move(name)), buffer_(1u << 20) {}

bool LineReader::fill() {
  if (eof_) return false;
  if (begin_ > 0) {  // compact: move the partial line to the front
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const std::size_t n = source_->read(buffer_.data() + end_, buffer_.size() - end_);
  if (n == 0) eof_ = true;
  end_ += n;
  return n > 0;
}

std::optional<Line> LineReader::next() {
  for (;;) {
    const char* base = buffer_.data();
    const void* nl = std::memchr(base + begin_ + scanned_, '\n', end_ - begin_ - scanned_);
    if (nl != nullptr) {
      const std::size_t at = static_cast<const char*>(nl) - base;
      std::size_t len = at - begin_;
      if (len > kMaxLine + 1 || (len == kMaxLine + 1 && base[at - 1] != '\r'))
        throw InputError({name_, line_ + 1, static_cast<std::uint32_t>(kMaxLine + 1)},
                         fmt::format("line longer than {} bytes", kMaxLine));
      Line line;
      line.number = ++line_;
      if (len > 0 && base[at - 1] == '\r') --len;
      line.text = std::string_view(base + begin_, len);
      consumed_ += at + 1 - begin_;
      begin_ = at + 1;
      scanned_ = 0;
      return line;
    }
    scanned_ = end_ - begin_;
    if (scanned_ > kMaxLine + 1)
      throw InputError({name_, line_ + 1, static_cast<std::uint32_t>(kMaxLine + 1)},
                       fmt::format("line longer than {} bytes", kMaxLine));
    if (!fill()) {
      if (begin_ == end_) return std::nullopt;
      Line line;  // the last line has no newline
      line.number = ++line_;
      std::size_t len = end_ - begin_;
      if (base[end_ - 1] == '\r') --len;
      line.text = std::string_view(base + begin_, len);
      line.terminated = false;
      consumed_ += end_ - begin_;
      begin_ = end_;
      scanned_ = 0;
      return line;
    }
  }
}

}  // namespace mmprint
