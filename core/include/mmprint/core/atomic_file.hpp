// An output file that appears only when complete: written to a temporary file beside the
// target, renamed over it by commit(). Destroyed without commit(), it leaves nothing behind.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace mmprint {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws mmprint::Error if it cannot be created
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Unbuffered: one write(2) per call, so callers hand it large pieces (their own buffers).
  void write(std::string_view bytes);  // throws mmprint::Error on a write error
  void commit();                       // fsync, close, rename into place
  const std::string& path() const { return path_; }

 private:
  class Flusher;  // makes a large file durable while it is still being written

  std::string path_;
  std::string temp_;
  int fd_ = -1;
  long long written_ = 0;  // bytes written so far
  long long handed_ = 0;   // bytes handed to the flusher
  std::unique_ptr<Flusher> flusher_;
};

}  // namespace mmprint
