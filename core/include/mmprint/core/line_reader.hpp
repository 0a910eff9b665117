// Streaming line reader: constant memory whatever the input size (a fixed 1 MiB buffer),
// from a file, standard input ("-") or memory.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mmprint {

// Where bytes come from. read() returns 0 at the end; it throws mmprint::Error on I/O errors.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::size_t read(char* buffer, std::size_t capacity) = 0;
  // Total size in bytes when known (regular files, memory), for progress reports.
  virtual std::optional<std::uint64_t> size() const { return std::nullopt; }
};

// Opens `path` ("-" = standard input). Throws mmprint::InputError when it cannot be opened.
std::unique_ptr<ByteSource> open_source(const std::string& path);

// Reads from a buffer that outlives the source (tests, fuzzing).
std::unique_ptr<ByteSource> memory_source(std::string_view bytes);

struct Line {
  std::string_view text;     // without the line end (LF or CRLF); valid until the next call
  std::uint64_t number = 0;  // 1-based
  bool terminated = true;    // false for a last line without a newline
};

class LineReader {
 public:
  static constexpr std::size_t kMaxLine = 64 * 1024;  // [bytes] longer lines are an error

  LineReader(std::unique_ptr<ByteSource> source, std::string name);

  // The next line, or nullopt at the end. Throws mmprint::InputError for a line longer than
  // kMaxLine.
  std::optional<Line> next();

  const std::string& name() const { return name_; }
  std::uint64_t bytes_read() const { return consumed_; }  // bytes of the lines returned so far
  std::optional<std::uint64_t> size() const { return source_->size(); }

 private:
  bool fill();  // reads more bytes after compacting; false at the end of the source

  std::unique_ptr<ByteSource> source_;
  std::string name_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;    // first unread byte
  std::size_t end_ = 0;      // one past the last valid byte
  std::size_t scanned_ = 0;  // bytes after begin_ already known to hold no newline
  bool eof_ = false;
  std::uint64_t line_ = 0;
  std::uint64_t consumed_ = 0;
};

}  // namespace mmprint
