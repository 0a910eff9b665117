// An output file that appears only when complete: written to a temporary file beside the
// target, renamed over it by commit(). Destroyed without commit(), it leaves nothing behind.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace mmprint::host {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws mmprint::Error if it cannot be created
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);  // throws mmprint::Error on a write error
  void commit();                       // flush, close, rename into place
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
};

}  // namespace mmprint::host
