// A CSV of numbers for the logs of `print` and `sim`.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/runtime/trajectory_csv.hpp"

namespace mmprint::runtime {

// A CSV of numbers, buffered, into an AtomicFile (nothing appears unless it completes).
class NumberCsv {
 public:
  // inputs: the files the run reads, which the CSV may not replace (AtomicFile).
  NumberCsv(const std::string& path, const char* header,
            const std::vector<std::string>& inputs = {})
      : file_(path, inputs) {
    buffer_ = header;
    buffer_ += '\n';
  }
  void row(std::initializer_list<double> values, int decimals = 7) {
    char cell[40];
    bool first = true;
    for (const double v : values) {
      if (!first) buffer_ += ',';
      first = false;
      buffer_.append(cell, write_fixed(cell, v, decimals));
    }
    buffer_ += '\n';
    if (buffer_.size() > (1u << 20)) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  void flush() {
    file_.write(buffer_);
    buffer_.clear();
  }
  AtomicFile file_;
  std::string buffer_;
};

}  // namespace mmprint::runtime
