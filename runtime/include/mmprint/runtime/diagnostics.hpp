// Collects the notes and warnings of a run, grouped by kind, in bounded memory.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mmprint/gcode/interpreter.hpp"

namespace mmprint::runtime {

class DiagnosticLog {
 public:
  static constexpr std::size_t kLinesKept = 8;    // lines listed per kind
  static constexpr std::size_t kKindsKept = 500;  // distinct kinds kept

  void add(const gcode::Diagnostic& d);

  std::uint64_t warnings() const { return warnings_; }
  std::uint64_t notes() const { return notes_; }
  // GCC-style lines, one per kind of warning: "FILE:LINE:COL: warning: ... (N times: lines ...)"
  std::vector<std::string> warning_lines() const;
  // One summary of the notes: "G29 (line 31), M115 (line 23)".
  std::string notes_summary() const;

 private:
  struct Group {
    gcode::Diagnostic first;
    std::uint64_t count = 0;
    std::vector<std::uint64_t> lines;
    std::size_t order = 0;
  };
  std::map<std::string, Group> groups_;
  std::uint64_t warnings_ = 0, notes_ = 0, dropped_ = 0;
};

}  // namespace mmprint::runtime
