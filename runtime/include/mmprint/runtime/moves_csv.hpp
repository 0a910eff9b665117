// The moves CSV of `mmprint check --moves` (its columns a contract scripts rely on): each move
// the interpreter makes of the file, as it comes, in constant memory:
//   line, kind, x, y, z [m world], e [mm of filament, cumulative], feed [m/s]
#pragma once

#include <fmt/format.h>

#include <string>
#include <vector>

#include "mmprint/core/atomic_file.hpp"
#include "mmprint/core/job.hpp"

namespace mmprint::runtime {

class MovesCsv {
 public:
  // Throws Error as AtomicFile does (it cannot be created, it would replace one of `inputs`).
  MovesCsv(const std::string& path, const std::vector<std::string>& inputs);
  void add(const Move& m);
  void commit();  // the file appears complete, or not at all

 private:
  void flush();
  AtomicFile file_;
  fmt::memory_buffer buffer_;
};

}  // namespace mmprint::runtime
