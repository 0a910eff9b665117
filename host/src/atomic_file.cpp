#include "mmprint/host/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "mmprint/core/error.hpp"

namespace mmprint::host {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(fmt::format("{}.tmp-{}", path_, ::getpid())) {
  file_ = std::fopen(temp_.c_str(), "wb");
  if (file_ == nullptr)
    throw Error(
        fmt::format("{}: error: cannot create the output file: {}", path_, std::strerror(errno)));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(temp_.c_str());
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw Error(fmt::format("{}: error: write failed: {}", path_, std::strerror(errno)));
}

void AtomicFile::commit() {
  const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int err = errno;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok || std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int e = ok ? errno : err;
    std::remove(temp_.c_str());
    throw Error(
        fmt::format("{}: error: cannot write the output file: {}", path_, std::strerror(e)));
  }
}

}  // namespace mmprint::host
