// An output file that appears only when complete: written to a temporary file beside the
// target, renamed over it by commit(). Destroyed without commit(), it leaves nothing behind.
//
// The temporary file is created by mkstemp(3) in the target's folder: an unpredictable name,
// created exclusively (O_EXCL), so a name or a symbolic link planted there by someone else
// cannot redirect the write. The target, when it exists, must be a regular file — never a
// device, a FIFO, a directory or a symbolic link, which the rename would replace — and must
// not be one of the run's own inputs.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mmprint {

class AtomicFile {
 public:
  // Throws mmprint::Error, naming `path`, if it cannot be created or may not be replaced:
  // `inputs` are the files this run reads ("-" and "" are skipped), which it must not
  // overwrite.
  explicit AtomicFile(std::string path, const std::vector<std::string>& inputs = {});
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Unbuffered: one write(2) per call, so callers hand it large pieces (their own buffers).
  void write(std::string_view bytes);  // throws mmprint::Error on a write error
  void commit();                       // fsync, close, rename into place
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }  // where it is written until commit()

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
