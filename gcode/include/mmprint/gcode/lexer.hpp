// G-code lexer: one line into its words, without interpreting them.
//
// Accepts what Marlin and Klipper accept: case-insensitive letters, ';' and '( )' comments,
// N line numbers and '*' checksums (verified), '%' delimiter lines, words without spaces
// (G1X10Y5E.4), numbers like +5, .5 and 5. Rejects, with the column: bad or missing numbers,
// NaN/Inf, values beyond double range, control and binary bytes, unclosed comments, a letter
// given twice. It never allocates on a good line and never throws.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace mmprint::gcode {

// A command word: G1, M862.3, T0.
struct Command {
  char letter = 0;  // 'G', 'M' or 'T'
  std::int32_t code = 0;
  std::int32_t sub = -1;  // the number after the dot, -1 if none (G1.0 counts as G1)
  std::uint32_t column = 0;
};

struct Param {
  double value = 0.0;
  std::uint32_t column = 0;  // 1-based column of the letter
};

struct Block {
  static constexpr int kMaxCommands = 8;

  std::uint32_t mask = 0;          // bit (L - 'A') set when parameter L is present
  std::uint32_t flags = 0;         // the subset of mask given without a number ("G28 X")
  std::uint32_t strings = 0;       // the subset of mask given a quoted string (M862.3 P "MK3S")
  std::uint32_t placeholders = 0;  // letters followed by an unreplaced slicer placeholder
                                   // ("Y{machine_depth}"): not in mask; column in params
  std::array<Param, 26> params{};  // by letter; valid where mask says so
  std::array<Command, kMaxCommands> commands{};
  int command_count = 0;
  std::string_view comment;       // text after the first ';' (without it)
  std::string_view text;          // the rest of the line of an opaque command (M117 text)
  std::int64_t line_number = -1;  // the N word, -1 if none
  bool has_checksum = false;
  bool percent = false;  // a '%' program delimiter line

  bool has(char letter) const { return (mask >> (letter - 'A')) & 1u; }
  double value(char letter) const { return params[letter - 'A'].value; }
  std::uint32_t column(char letter) const { return params[letter - 'A'].column; }
  bool empty() const { return command_count == 0 && mask == 0 && !percent; }
};

struct LexError {
  std::uint32_t column = 0;  // 1-based
  std::string message;
};

// Tells which commands the lexer must not split into words: the rest of their line, up to a
// ';' comment, is kept whole in Block::text (M117's message; the arguments of a command the
// interpreter does not execute, such as "M115 U3.10.1", which Marlin would not parse either).
using OpaquePredicate = bool (*)(const Command& command);

// Lexes one line (without its line end). Returns false and fills `error` on bad input.
bool lex_line(std::string_view line, Block& block, LexError& error,
              OpaquePredicate opaque = nullptr);

}  // namespace mmprint::gcode
