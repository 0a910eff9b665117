#include "mmprint/gcode/lexer.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstring>

namespace mmprint::gcode {

namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

inline bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }
inline bool is_letter(char c) { return static_cast<unsigned char>((c | 0x20) - 'a') < 26; }
inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string printable(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return fmt::format("'{}'", c);
  return fmt::format("byte 0x{:02X}", u);
}

// Checks a comment's bytes: text of any encoding, but no control bytes.
bool check_comment(std::string_view s, std::size_t offset, LexError& err) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if ((u < 0x20 && u != '\t') || u == 0x7f) {
      err.column = static_cast<std::uint32_t>(offset + i + 1);
      err.message = u == '\r' ? "carriage return inside a line (old Mac line endings?)"
                              : fmt::format("binary {} in a comment", printable(s[i]));
      return false;
    }
  }
  return true;
}

// Scans a decimal number at s[i]: [+-]? (digits [. digits*] | . digits). On success stores
// the value and moves i past it. G-code has no exponent: "1e5" is the word 1 then E5.
bool scan_number(std::string_view s, std::size_t& i, double& value, char letter,
                 std::size_t start_col, LexError& err) {
  const std::size_t n = s.size();
  while (i < n && is_blank(s[i])) ++i;  // "X 10": Marlin and RepRap allow it
  const std::size_t begin = i;
  bool negative = false;
  if (i < n && (s[i] == '+' || s[i] == '-')) {
    negative = s[i] == '-';
    ++i;
  }
  // Accumulate every digit; past 19 the mantissa wraps, but then the slow path below reads
  // the text again, so no branch is needed in the loops.
  const char* const base = s.data();
  const char* p = base + i;
  const char* const end = base + n;
  std::uint64_t mant = 0;
  const std::size_t int_begin = i;
  while (p < end && is_digit(*p)) mant = mant * 10 + static_cast<std::uint64_t>(*p++ - '0');
  int frac = 0;
  const bool dot = p < end && *p == '.';
  if (dot) {
    const char* const frac_begin = ++p;
    while (p < end && is_digit(*p)) mant = mant * 10 + static_cast<std::uint64_t>(*p++ - '0');
    frac = static_cast<int>(p - frac_begin);
  }
  const int digits = static_cast<int>(p - (base + int_begin)) - (dot ? 1 : 0);
  i = static_cast<std::size_t>(p - base);
  const bool any = digits > 0;
  if (!any) {
    const std::size_t j = int_begin;  // after the sign
    std::string_view rest = s.substr(j, 3);
    char low[3] = {0, 0, 0};
    for (std::size_t k = 0; k < rest.size(); ++k) low[k] = static_cast<char>(rest[k] | 0x20);
    err.column = static_cast<std::uint32_t>(start_col);
    if (std::string_view(low, rest.size()) == "nan" || std::string_view(low, rest.size()) == "inf")
      err.message = fmt::format("{} is NaN or Inf: G-code numbers must be finite", letter);
    else if (begin < n)
      err.message = fmt::format("{} needs a number, found {}", letter, printable(s[begin]));
    else
      err.message = fmt::format("{} needs a number", letter);
    return false;
  }
  // A number must end at a word boundary: "X1.2.3" or "X1-2" are errors, not two words.
  if (i < n && (s[i] == '.' || s[i] == '+' || s[i] == '-' || is_digit(s[i]))) {
    std::size_t j = i;
    while (j < n && !is_blank(s[j]) && !is_letter(s[j]) && s[j] != ';' && s[j] != '(') ++j;
    err.column = static_cast<std::uint32_t>(start_col);
    err.message = fmt::format("bad number for {}: '{}'", letter, s.substr(begin, j - begin));
    return false;
  }
  if (digits <= 19 && frac <= 22 && mant <= (std::uint64_t{1} << 53)) {
    // Both operands exact: one correctly rounded division gives the nearest double.
    value = static_cast<double>(mant) / kPow10[frac];
  } else {
    std::size_t from = begin + ((s[begin] == '+' || s[begin] == '-') ? 1 : 0);
    double v = 0.0;
    const auto r = std::from_chars(s.data() + from, s.data() + i, v, std::chars_format::fixed);
    if (r.ec == std::errc::result_out_of_range || !std::isfinite(v)) {
      err.column = static_cast<std::uint32_t>(start_col);
      err.message = fmt::format("number for {} is out of range: '{}'", letter,
                                s.substr(begin, std::min<std::size_t>(i - begin, 40)));
      return false;
    }
    if (r.ec != std::errc() || r.ptr != s.data() + i) {
      err.column = static_cast<std::uint32_t>(start_col);
      err.message = fmt::format("bad number for {}: '{}'", letter, s.substr(begin, i - begin));
      return false;
    }
    value = v;
  }
  if (negative) value = -value;
  return true;
}

// Scans a command number: digits [. digits], no sign.
bool scan_code(std::string_view s, std::size_t& i, Command& cmd, LexError& err) {
  const std::size_t n = s.size();
  while (i < n && is_blank(s[i])) ++i;
  const std::size_t begin = i;
  std::int64_t code = 0;
  while (i < n && is_digit(s[i])) {
    code = code * 10 + (s[i] - '0');
    if (code > 99999) {
      err.column = cmd.column;
      err.message = fmt::format("{} code is out of range", cmd.letter);
      return false;
    }
    ++i;
  }
  if (i == begin) {
    err.column = cmd.column;
    err.message = i < n
                      ? fmt::format("{} needs a code number, found {}", cmd.letter, printable(s[i]))
                      : fmt::format("{} needs a code number", cmd.letter);
    return false;
  }
  cmd.code = static_cast<std::int32_t>(code);
  cmd.sub = -1;
  if (i < n && s[i] == '.') {
    ++i;
    const std::size_t sb = i;
    std::int64_t sub = 0;
    while (i < n && is_digit(s[i])) {
      sub = sub * 10 + (s[i] - '0');
      if (sub > 999) {
        err.column = cmd.column;
        err.message = fmt::format("{} sub-code is out of range", cmd.letter);
        return false;
      }
      ++i;
    }
    if (i == sb) {
      err.column = cmd.column;
      err.message = fmt::format("bad code for {}: '{}'", cmd.letter, s.substr(begin, i - begin));
      return false;
    }
    if (sub != 0) cmd.sub = static_cast<std::int32_t>(sub);
  }
  if (i < n && (s[i] == '.' || s[i] == '+' || s[i] == '-' || is_digit(s[i]))) {
    err.column = cmd.column;
    err.message = fmt::format("bad code for {}: '{}'", cmd.letter, s.substr(begin, i + 1 - begin));
    return false;
  }
  return true;
}

// True when the word at s[i] has no number: blanks, then the end, a comment, a checksum or
// another letter (but not "nan"/"inf", which scan_number reports).
bool is_flag(std::string_view s, std::size_t i) {
  const std::size_t n = s.size();
  std::size_t j = i;
  while (j < n && is_blank(s[j])) ++j;
  if (j == n) return true;
  const char c = s[j];
  if (c == ';' || c == '(' || c == '*') return true;
  if (!is_letter(c)) return false;
  if (j + 3 <= n) {
    char low[3] = {static_cast<char>(s[j] | 0x20), static_cast<char>(s[j + 1] | 0x20),
                   static_cast<char>(s[j + 2] | 0x20)};
    const std::string_view w(low, 3);
    if (w == "nan" || w == "inf") return false;  // "Xnan", "X inf": scan_number reports it
  }
  return true;
}

}  // namespace

bool lex_line(std::string_view s, Block& b, LexError& err, OpaquePredicate opaque) {
  b.mask = 0;
  b.flags = 0;
  b.strings = 0;
  b.placeholders = 0;
  b.command_count = 0;
  b.comment = {};
  b.text = {};
  b.line_number = -1;
  b.has_checksum = false;
  b.percent = false;

  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const char c = s[i];
    if (is_blank(c)) {
      ++i;
      continue;
    }
    const std::uint32_t col = static_cast<std::uint32_t>(i + 1);
    if (is_letter(c)) {
      const char L = static_cast<char>(c & ~0x20);
      ++i;
      if (L == 'G' || L == 'M' || (L == 'T' && b.command_count == 0)) {
        // A command word. On an M or T line every later word is a parameter (Marlin:
        // "M104 S200 T0"); on a G line later G words are further commands.
        const bool is_command = b.command_count == 0 || (L == 'G' && b.commands[0].letter == 'G');
        if (is_command) {
          if (b.command_count == Block::kMaxCommands) {
            err.column = col;
            err.message = "too many commands on one line";
            return false;
          }
          Command& cmd = b.commands[b.command_count];
          cmd.letter = L;
          cmd.column = col;
          if (!scan_code(s, i, cmd, err)) return false;
          ++b.command_count;
          if (b.command_count == 1 && opaque != nullptr && opaque(cmd)) {
            // The rest of the line, up to a ';' comment, is the argument.
            std::size_t j = i;
            if (j < n && is_blank(s[j])) ++j;
            std::size_t k = j;
            while (k < n && s[k] != ';') ++k;
            std::size_t e = k;
            while (e > j && is_blank(s[e - 1])) --e;
            b.text = s.substr(j, e - j);
            if (!check_comment(b.text, j, err)) return false;
            i = k;  // a ';' comment may follow
            continue;
          }
          continue;
        }
      }
      if (L == 'N' && b.command_count == 0 && b.mask == 0 && b.line_number < 0) {
        double v = 0;
        if (!scan_number(s, i, v, L, col, err)) return false;
        if (v < 0 || v != std::floor(v) || v > 2147483647.0) {
          err.column = col;
          err.message = "N needs a whole line number from 0 to 2147483647";
          return false;
        }
        b.line_number = static_cast<std::int64_t>(v);
        continue;
      }
      const std::uint32_t bit = 1u << (L - 'A');
      if (b.mask & bit) {
        err.column = col;
        err.message = fmt::format("{} is given twice on one line", L);
        return false;
      }
      Param& p = b.params[L - 'A'];
      p.column = col;
      std::size_t j = i;
      while (j < n && is_blank(s[j])) ++j;
      if (j < n && (s[j] == '"' || s[j] == '{')) {
        // A quoted string (Prusa's M862.3 P "MK3S") or a slicer placeholder the slicer did
        // not replace (Cura's "Y{machine_depth}").
        const char close = s[j] == '"' ? '"' : '}';
        const void* e = std::memchr(s.data() + j + 1, close, n - j - 1);
        if (e == nullptr) {
          err.column = static_cast<std::uint32_t>(j + 1);
          err.message = close == '"' ? "unclosed '\"' string" : "unclosed '{' placeholder";
          return false;
        }
        i = static_cast<const char*>(e) - s.data() + 1;
        if (i < n && !is_blank(s[i]) && !is_letter(s[i]) && s[i] != ';' && s[i] != '(' &&
            s[i] != '*') {
          err.column = col;
          err.message = fmt::format("unexpected {} after the {} of {}", printable(s[i]),
                                    close == '"' ? "string" : "placeholder", L);
          return false;
        }
        if (!check_comment(s.substr(j, i - j), j, err)) return false;
        p.value = 0.0;
        if (close == '"') {
          b.strings |= bit;
          b.mask |= bit;
        } else {
          b.placeholders |= bit;
        }
        continue;
      }
      if (is_flag(s, i)) {
        // A letter without a number ("G28 X", "M84 E"): Marlin's flags. Whether the command
        // allows it is the interpreter's call.
        p.value = 0.0;
        b.flags |= bit;
      } else if (!scan_number(s, i, p.value, L, col, err)) {
        return false;
      }
      b.mask |= bit;
      continue;
    }
    switch (c) {
      case ';':
        b.comment = s.substr(i + 1);
        if (!check_comment(b.comment, i + 1, err)) return false;
        i = n;
        break;
      case '(': {
        const void* close = std::memchr(s.data() + i + 1, ')', n - i - 1);
        if (close == nullptr) {
          err.column = col;
          err.message = "'(' comment is not closed on this line";
          return false;
        }
        const std::size_t j = static_cast<const char*>(close) - s.data();
        if (!check_comment(s.substr(i + 1, j - i - 1), i + 1, err)) return false;
        i = j + 1;
        break;
      }
      case '*': {
        // Checksum: XOR of every byte before the '*' (Marlin, RepRap). Only blanks and a
        // comment may follow it.
        std::size_t j = i + 1;
        int value = 0;
        const std::size_t db = j;
        while (j < n && is_digit(s[j]) && j - db < 4) value = value * 10 + (s[j++] - '0');
        std::size_t k = j;
        while (k < n && is_blank(s[k])) ++k;
        if (j == db || value > 255 || (k < n && s[k] != ';')) {
          err.column = col;
          err.message =
              "bad checksum: '*' must be followed by a number 0..255 at the end of the line";
          return false;
        }
        unsigned sum = 0;
        for (std::size_t q = 0; q < i; ++q) sum ^= static_cast<unsigned char>(s[q]);
        if (static_cast<int>(sum) != value) {
          err.column = col;
          err.message =
              fmt::format("checksum mismatch: the line says *{}, its bytes give *{}", value, sum);
          return false;
        }
        b.has_checksum = true;
        if (k < n) {
          b.comment = s.substr(k + 1);
          if (!check_comment(b.comment, k + 1, err)) return false;
        }
        i = n;
        break;
      }
      case '%':
        if (b.command_count == 0 && b.mask == 0 && b.line_number < 0) {
          std::size_t k = i + 1;
          while (k < n && is_blank(s[k])) ++k;
          if (k == n || s[k] == ';') {
            b.percent = true;
            if (k < n) b.comment = s.substr(k + 1);
            i = n;
            break;
          }
        }
        err.column = col;
        err.message = "'%' must stand alone on its line (program delimiter)";
        return false;
      default: {
        const auto u = static_cast<unsigned char>(c);
        err.column = col;
        if (u == '\r')
          err.message = "carriage return inside a line (old Mac line endings?)";
        else if (u < 0x20 || u == 0x7f)
          err.message = fmt::format("binary {} in the line", printable(c));
        else if (u >= 0x80)
          err.message = fmt::format("unexpected non-ASCII {} outside a comment", printable(c));
        else
          err.message = fmt::format("unexpected character {}", printable(c));
        return false;
      }
    }
  }
  return true;
}

}  // namespace mmprint::gcode
