#include "mmprint/core/text.hpp"

#include <fmt/format.h>

#include <cmath>

namespace mmprint {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) return fmt::format("{:.1f} s", s);
  const auto total = static_cast<std::uint64_t>(std::llround(s));
  const std::uint64_t h = total / 3600, m = (total / 60) % 60, sec = total % 60;
  if (h > 0) return fmt::format("{} h {:02} min {:02} s", h, m, sec);
  return fmt::format("{} min {:02} s", m, sec);
}

std::string format_count(std::uint64_t n) {
  std::string digits = fmt::format("{}", n);
  std::string out;
  const std::size_t len = digits.size();
  for (std::size_t i = 0; i < len; ++i) {
    if (i > 0 && (len - i) % 3 == 0) out += ' ';
    out += digits[i];
  }
  return out;
}

std::string format_signed_count(std::int64_t n) {
  const std::uint64_t magnitude =
      n < 0 ? 0 - static_cast<std::uint64_t>(n) : static_cast<std::uint64_t>(n);
  std::string out = format_count(magnitude);
  if (n < 0) out.insert(out.begin(), '-');
  return out;
}

std::string format_bytes(std::uint64_t n) {
  if (n < 1000) return fmt::format("{} B", n);
  if (n < 1000 * 1000) return fmt::format("{:.1f} kB", static_cast<double>(n) / 1e3);
  if (n < 1000ull * 1000 * 1000) return fmt::format("{:.1f} MB", static_cast<double>(n) / 1e6);
  return fmt::format("{:.2f} GB", static_cast<double>(n) / 1e9);
}

}  // namespace mmprint
