// The G-code front end in one object: bytes -> lines -> words -> Moves and Actions, pulled
// one item at a time in constant memory.
//
//   gcode::Reader reader(open_source(path), path, config, options);
//   while (const gcode::Item* item = reader.next()) { ... }
#pragma once

#include <memory>
#include <string>

#include "mmprint/gcode/interpreter.hpp"
#include "mmprint/gcode/lexer.hpp"
#include "mmprint/core/line_reader.hpp"

namespace mmprint::gcode {

class Reader {
 public:
  Reader(std::unique_ptr<ByteSource> source, std::string name, const Config& config,
         Options options = {});

  // The next item, or nullptr at the end of the job (end of input, M112, closing '%').
  // The pointer is valid until the next call. Throws InputError on bad input.
  const Item* next();

  std::uint64_t lines() const { return last_line_; }  // lines read so far
  std::uint64_t bytes_read() const { return lines_.bytes_read(); }
  std::optional<std::uint64_t> size() const { return lines_.size(); }
  const Interpreter& interpreter() const { return interp_; }
  const std::string& name() const { return lines_.name(); }
  bool halted() const { return interp_.halted(); }  // stopped by M112

 private:
  LineReader lines_;
  Interpreter interp_;
  Block block_;
  LexError lex_error_;
  std::uint64_t last_line_ = 0;
  bool done_ = false;
};

}  // namespace mmprint::gcode
