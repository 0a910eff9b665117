#include "mmprint/runtime/trajectory_csv.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace mmprint::runtime {

namespace {
constexpr std::size_t kBuffer = 1 << 20;  // flushed when less than a row's worth is left
constexpr std::size_t kRowMax = 25 * 32;
constexpr std::uint64_t kPow10[] = {1,      10,      100,      1000,      10000,
                                    100000, 1000000, 10000000, 100000000, 1000000000};
}  // namespace

namespace {

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Exactly N digits of v < 10^N, two at a time; every divisor a constant (a multiplication).
template <int N>
inline void put_digits(char* p, std::uint32_t v) {
  if constexpr (N == 1) {
    p[0] = static_cast<char>('0' + v);
  } else if constexpr (N >= 2) {
    constexpr auto low = static_cast<std::uint32_t>(kPow10[N - 2]);
    const std::uint32_t pair = v / low;
    std::memcpy(p, kPairs + 2 * pair, 2);
    put_digits<N - 2>(p + 2, v - pair * low);
  }
}

// The eight decimal digits of v < 10^8, one per byte, the first in the lowest byte (raw
// values 0..9, not yet characters): split into halves of four digits, then pairs, then
// digits, every lane of the 64-bit word at once (SWAR: each multiplication by a reciprocal
// stays inside its lane).
inline std::uint64_t digits8(std::uint32_t v) {
  const std::uint32_t hi = v / 10000;
  std::uint64_t x = hi | (std::uint64_t{v - hi * 10000} << 32);            // 2 lanes of 4
  const std::uint64_t h100 = ((x * 10486) >> 20) & 0x0000007F0000007FULL;  // lane / 100
  x = h100 | ((x - h100 * 100) << 16);                                     // 4 lanes of 2
  const std::uint64_t h10 = ((x * 103) >> 10) & 0x000F000F000F000FULL;     // lane / 10
  return h10 | ((x - h10 * 10) << 8);                                      // 8 lanes of 1
}

// The digits of units·10^−D (units > 0), trailing zeros dropped ("0.25", not "0.2500000":
// fewer bytes to write), written straight to the output with room for 8 bytes past the end.
template <int D>
[[gnu::always_inline]] inline char* fixed_units(char* p, std::uint64_t units, bool negative) {
  constexpr std::uint64_t scale = kPow10[D];
  if (negative) *p++ = '-';
  const std::uint64_t whole = units / scale;
  auto frac = static_cast<std::uint32_t>(units - whole * scale);
  // The integer part: up to four digits (times below 2.7 h, filament below 10 m) from the
  // pairs' table, longer ones by to_chars.
  if (whole < 10) {
    *p++ = static_cast<char>('0' + whole);
  } else if (whole < 100) {
    std::memcpy(p, kPairs + 2 * whole, 2);
    p += 2;
  } else if (whole < 1000) {
    p[0] = static_cast<char>('0' + whole / 100);
    std::memcpy(p + 1, kPairs + 2 * (whole % 100), 2);
    p += 3;
  } else if (whole < 10000) {
    std::memcpy(p, kPairs + 2 * (whole / 100), 2);
    std::memcpy(p + 2, kPairs + 2 * (whole % 100), 2);
    p += 4;
  } else {
    p = std::to_chars(p, p + 20, whole).ptr;
  }
  if (frac == 0) return p;
  *p++ = '.';
  if constexpr (D <= 8 && std::endian::native == std::endian::little) {
    // frac as eight digits, D of them significant: its leading 8 − D are zeros.
    const std::uint64_t d = digits8(frac);
    const int trailing_zeros = std::countl_zero(d) / 8;  // d ≠ 0: frac > 0
    const std::uint64_t text = (d + 0x3030303030303030ULL) >> (8 * (8 - D));
    std::memcpy(p, &text, 8);
    return p + (D - trailing_zeros);
  } else {
    put_digits<D>(p, frac);
    int i = D;
    while (p[i - 1] == '0') --i;
    return p + i;
  }
}

// write_fixed for a decimals count known when compiling: its divisions become multiplications,
// and the digits come two at a time from a table.
template <int D>
char* fixed(char* p, double v) {
  static_assert(D >= 1 && D <= 9);
  const double a = v < 0 ? -v : v;
  if (!(a < 1e9)) {  // also NaN and infinities
    const int n = std::snprintf(p, 32, "%.17g", v);
    return p + (n > 0 ? n : 0);
  }
  // Through int64: |v| < 1e9 keeps a·10^D below 2^63, and the signed conversion is one
  // instruction (the unsigned one a compare and two paths).
  const auto units = static_cast<std::uint64_t>(
      static_cast<std::int64_t>(a * static_cast<double>(kPow10[D]) + 0.5));
  if (units == 0) {  // no "-0"
    *p++ = '0';
    return p;
  }
  return fixed_units<D>(p, units, v < 0);
}

// "0," … "255,": a byte and its comma, four bytes copied at once.
struct ByteText {
  char text[4];
  std::uint8_t length;
};
constexpr std::array<ByteText, 256> kByteText = [] {
  std::array<ByteText, 256> t{};
  for (int b = 0; b < 256; ++b) {
    ByteText& e = t[static_cast<std::size_t>(b)];
    int n = 0;
    if (b >= 100) e.text[n++] = static_cast<char>('0' + b / 100);
    if (b >= 10) e.text[n++] = static_cast<char>('0' + b / 10 % 10);
    e.text[n++] = static_cast<char>('0' + b % 10);
    e.text[n++] = ',';
    e.length = static_cast<std::uint8_t>(n);
  }
  return t;
}();

}  // namespace

char* write_fixed(char* p, double v, int decimals) {
  switch (decimals) {
    case 1:
      return fixed<1>(p, v);
    case 2:
      return fixed<2>(p, v);
    case 3:
      return fixed<3>(p, v);
    case 4:
      return fixed<4>(p, v);
    case 5:
      return fixed<5>(p, v);
    case 6:
      return fixed<6>(p, v);
    case 7:
      return fixed<7>(p, v);
    case 8:
      return fixed<8>(p, v);
    case 9:
      return fixed<9>(p, v);
    default: {
      const int n = std::snprintf(p, 32, "%.0f", v == 0 ? 0.0 : v);
      return p + (n > 0 ? n : 0);
    }
  }
}

const char* TrajectoryCsv::header() {
  return "t,line,x_d,y_d,z_d,x,y,z,x_q,y_q,theta_q,rot_q,z_q,r_q,v,omega,rot_dot,z_dot,r_dot,"
         "beta_left,beta_right,beta_rot,beta_z,beta_r,e";
}

TrajectoryCsv::TrajectoryCsv(const std::string& path, const std::vector<std::string>& inputs)
    : file_(path, inputs), buffer_(kBuffer, '\0') {
  const std::size_t n = std::strlen(header());
  std::memcpy(buffer_.data(), header(), n);
  buffer_[n] = '\n';
  used_ = n + 1;
}

template <int D>
[[gnu::always_inline]] inline char* TrajectoryCsv::cached(char* p, double v, Cell& cell) {
  const double a = v < 0 ? -v : v;
  if (!(a < 1e9)) {
    cell.text = nullptr;
    return fixed<D>(p, v);
  }
  // Through int64: |v| < 1e9 keeps a·10^D below 2^63, and the signed conversion is one
  // instruction (the unsigned one a compare and two paths).
  const auto units = static_cast<std::uint64_t>(
      static_cast<std::int64_t>(a * static_cast<double>(kPow10[D]) + 0.5));
  const std::int64_t key =
      v < 0 ? -static_cast<std::int64_t>(units) : static_cast<std::int64_t>(units);
  if (key == cell.key && cell.text != nullptr) {
    // The same text as in the row before: copied from there, a row back in the buffer (long
    // stored: copying text just written would stall on store forwarding).
    std::memcpy(p, cell.text, 24);
    cell.text = p;
    return p + cell.length;
  }
  char* const start = p;
  if (units == 0)
    *p++ = '0';
  else
    p = fixed_units<D>(p, units, v < 0);
  cell.key = key;
  cell.text = start;
  cell.length = static_cast<std::uint8_t>(p - start);
  return p;
}

void TrajectoryCsv::add(const TrajectoryRow& r) {
  if (kBuffer - used_ < kRowMax) flush();
  char* const start = buffer_.data() + used_;
  char* p = start;
  p = fixed<7>(p, r.t);
  *p++ = ',';
  // The line too repeats (a move takes a few periods).
  const auto line = static_cast<std::int64_t>(r.line);
  if (line == line_cell_.key && line_cell_.text != nullptr) {
    std::memcpy(p, line_cell_.text, 24);
    line_cell_.text = p;
    p += line_cell_.length;
  } else {
    char* const at = p;
    p = std::to_chars(p, p + 20, r.line).ptr;
    line_cell_ = {line, at, static_cast<std::uint8_t>(p - at)};
  }
  *p++ = ',';
  // Many columns repeat from row to row (a layer's z, a standing platform, a joint at rest):
  // each keeps its last text.
  Cell* cell = cells_.data();
  const auto num = [&](double v) {
    p = cached<7>(p, v, *cell++);
    *p++ = ',';
  };
  for (int i = 0; i < 3; ++i) num(r.x_d[i]);
  for (int i = 0; i < 3; ++i) num(r.x[i]);
  for (int i = 0; i < 6; ++i) num(r.q[i]);
  for (int i = 0; i < 5; ++i) num(r.eta[i]);
  for (const std::uint8_t b : r.beta) {
    const ByteText& t = kByteText[b];
    std::memcpy(p, t.text, 4);
    p += t.length;
  }
  p = cached<6>(p, r.e_mm, *cell);
  *p++ = '\n';
  used_ += static_cast<std::size_t>(p - start);
  ++rows_;
}

void TrajectoryCsv::flush() {
  for (Cell& c : cells_) c.text = nullptr;  // the buffer starts over
  line_cell_.text = nullptr;
  file_.write(std::string_view(buffer_.data(), used_));
  bytes_ += used_;
  used_ = 0;
}

void TrajectoryCsv::commit() {
  flush();
  file_.commit();
}

}  // namespace mmprint::runtime
